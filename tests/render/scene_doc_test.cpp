// docs/scene-format.md cannot drift from the parser: its key table lists exactly the keys
// parse_scene accepts (render::scene_keys, the list the parser checks objects against), its
// effect table exactly the effect names, every default written as a JSON value is the value a
// minimal scene gets, and its example parses. Each key is also tried on the parser: a scene
// naming it must not fail as an unknown key.
#include <gtest/gtest.h>

#include <cstdlib>
#include <regex>
#include <set>

#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/render/scene.hpp"

namespace tviv::test {
namespace {

using nlohmann::json;

std::string doc_text() {
  const char* src = std::getenv("TVIV_SOURCE_DIR");
  return read_text(std::filesystem::path(src ? src : ".") / "docs" / "scene-format.md");
}

// The table rows under the heading `## title`: the cells of each "| ... |" line, header and
// separator rows dropped.
std::vector<std::vector<std::string>> table_rows(const std::string& doc, const std::string& title) {
  std::vector<std::vector<std::string>> rows;
  const std::size_t start = doc.find("\n## " + title + "\n");
  if (start == std::string::npos) return rows;
  const std::size_t end = doc.find("\n## ", start + 4);
  std::istringstream in(doc.substr(start, end == std::string::npos ? std::string::npos : end - start));
  int seen = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("|", 0) != 0) continue;
    if (seen++ < 2) continue;  // the header row and |---|
    std::vector<std::string> cells;
    std::size_t pos = 1;
    while (pos < line.size()) {
      const std::size_t bar = line.find(" |", pos);
      if (bar == std::string::npos) break;
      std::string cell = line.substr(pos, bar - pos);
      while (!cell.empty() && cell.front() == ' ') cell.erase(0, 1);
      cells.push_back(cell);
      pos = bar + 2;
    }
    rows.push_back(cells);
  }
  return rows;
}

std::string unquote(const std::string& cell) {  // `key` -> key
  return cell.size() >= 2 && cell.front() == '`' && cell.back() == '`' ? cell.substr(1, cell.size() - 2)
                                                                       : cell;
}

std::set<std::string> first_column(const std::vector<std::vector<std::string>>& rows) {
  std::set<std::string> out;
  for (const auto& r : rows)
    if (!r.empty()) out.insert(unquote(r[0]));
  return out;
}

json minimal() { return {{"data", "d.vti"}, {"interval", {0, 1}}, {"effects", {"volume"}}}; }

// The value at a dotted path, or null.
json at_path(const json& j, const std::string& path) {
  const json* cur = &j;
  std::istringstream parts(path);
  for (std::string part; std::getline(parts, part, '.');) {
    if (!cur->is_object() || !cur->contains(part)) return nullptr;
    cur = &(*cur)[part];
  }
  return *cur;
}

// Numbers compared as floats: colours are stored as float, so 0.8 in the page is 0.8f in the
// scene; no other tolerance.
bool same_value(const json& a, const json& b) {
  if (a.is_number() && b.is_number()) return float(a.get<double>()) == float(b.get<double>());
  if (a.is_array() && b.is_array()) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!same_value(a[i], b[i])) return false;
    return true;
  }
  return a == b;
}

TEST(SceneDoc, KeyTableListsExactlyTheKeysTheParserAccepts) {
  const auto rows = table_rows(doc_text(), "Keys");
  ASSERT_FALSE(rows.empty()) << "no key table under '## Keys' in docs/scene-format.md";
  const std::set<std::string> documented = first_column(rows);
  const std::set<std::string> accepted(render::scene_keys().begin(), render::scene_keys().end());
  for (const auto& k : accepted) EXPECT_TRUE(documented.count(k)) << "undocumented key " << k;
  for (const auto& k : documented) EXPECT_TRUE(accepted.count(k)) << "documented, not accepted: " << k;
  EXPECT_EQ(documented.size(), rows.size()) << "a key documented twice";
}

// scene_keys is what the parser checks against: each key (with a value of the documented
// value) is not an unknown key, and a sibling not in the list is.
TEST(SceneDoc, TheParserAcceptsEveryListedKeyAndNoOther) {
  for (const std::string& key : render::scene_keys()) {
    SCOPED_TRACE(key);
    json j = minimal();
    const std::size_t dot = key.rfind('.');
    const std::string parent = dot == std::string::npos ? "" : key.substr(0, dot);
    json& object = parent.empty() ? j : j[json::json_pointer("/" + std::regex_replace(parent, std::regex("\\."), "/"))];
    const std::string leaf = dot == std::string::npos ? key : key.substr(dot + 1);
    if (!object.contains(leaf)) object[leaf] = json::object();  // objects: the wrong type for leaves
    object["~stray"] = 1;  // '~' sorts after every key: the listed key is checked first
    try {
      render::parse_scene(j, "s.json");
      ADD_FAILURE() << "~stray beside " << key << " accepted";
    } catch (const InputError& e) {
      const std::string where = e.where();
      // Either the stray sibling is named (the key itself passed the key check), or the key's
      // value type is refused: never "unknown key" for the listed key.
      if (std::string(e.what()).find("unknown key") != std::string::npos)
        EXPECT_EQ(where, parent.empty() ? "~stray" : parent + ".~stray") << e.what();
    }
  }
}

TEST(SceneDoc, EffectTableListsExactlyTheEffectNames) {
  const auto rows = table_rows(doc_text(), "Effects");
  ASSERT_FALSE(rows.empty()) << "no effect table under '## Effects'";
  const std::set<std::string> documented = first_column(rows);
  const std::set<std::string> accepted(render::scene_effect_names().begin(),
                                       render::scene_effect_names().end());
  EXPECT_EQ(documented, accepted);
}

TEST(SceneDoc, DocumentedDefaultsAreTheParsersDefaults) {
  const json defaults = render::scene_to_json(render::parse_scene(minimal(), "s.json"));
  int checked = 0;
  for (const auto& row : table_rows(doc_text(), "Keys")) {
    ASSERT_GE(row.size(), 3u);
    const std::string key = unquote(row[0]), cell = row[2];
    if (cell.size() < 2 || cell.front() != '`') continue;  // "required", "fitted", "below", ...
    SCOPED_TRACE(key + " default " + cell);
    const json documented = json::parse(unquote(cell));
    EXPECT_TRUE(same_value(documented, at_path(defaults, key)))
        << "the parser's default is " << at_path(defaults, key).dump();
    ++checked;
  }
  EXPECT_GE(checked, 20);  // the table gives most defaults as values
}

TEST(SceneDoc, TheExampleParses) {
  const std::string doc = doc_text();
  const std::size_t start = doc.find("```json\n");
  ASSERT_NE(start, std::string::npos);
  const std::size_t end = doc.find("```", start + 8);
  const json example = json::parse(doc.substr(start + 8, end - start - 8));
  const render::Scene s = render::parse_scene(example, "docs/scene-format.md");
  EXPECT_EQ(s.data, std::vector<std::string>{"viscous-fingers/data.csv"});
  EXPECT_EQ(s.boundary_surfaces.size(), 2u);
}

}  // namespace
}  // namespace tviv::test
