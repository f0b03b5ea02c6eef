// The one validator report (check_report.hpp): to_json writes every field under its own key,
// summary() names a failing check and its worst offender, and a consistency, a thickness and a
// table check write the same keys.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "tviv/geometry/table_generation.hpp"
#include "tviv/validate/check_report.hpp"
#include "tviv/validate/consistency.hpp"
#include "tviv/validate/table_checks.hpp"
#include "tviv/validate/thickness.hpp"

namespace tviv {
namespace {

// Every field away from its default, each to a value no other field has.
CheckReport every_field_set() {
  CheckReport r;
  r.name = "the-check";
  r.passed = false;
  r.skipped = true;
  r.checked = 11;
  r.failures = 12;
  r.skipped_items = 13;
  r.counts = {{"inverted", 14}, {"zero", 0}};
  r.detail = "what was measured";
  r.worst = "simplex 15 is upside down";
  r.worst_kind = "simplex";
  r.worst_index = 15;
  r.worst_cell = 16;
  r.worst_value = -17.5;
  r.worst_ratio = 18.25;
  r.max_relative_error = 19.125;
  r.fraction = 0.375;
  return r;
}

std::set<std::string> keys(const nlohmann::json& j) {
  std::set<std::string> k;
  for (const auto& [key, value] : j.items()) k.insert(key);
  return k;
}

TEST(CheckReport, ToJsonWritesEveryFieldUnderItsKey) {
  const CheckReport r = every_field_set();
  const nlohmann::json j = to_json(r);
  EXPECT_EQ(j.at("name"), "the-check");
  EXPECT_EQ(j.at("passed"), false);
  EXPECT_EQ(j.at("skipped"), true);
  EXPECT_EQ(j.at("checked"), 11);
  EXPECT_EQ(j.at("failures"), 12);
  EXPECT_EQ(j.at("skipped_items"), 13);
  EXPECT_EQ(j.at("counts").at("inverted"), 14);
  EXPECT_EQ(j.at("counts").at("zero"), 0);
  EXPECT_EQ(j.at("detail"), "what was measured");
  EXPECT_EQ(j.at("worst"), "simplex 15 is upside down");
  EXPECT_EQ(j.at("worst_kind"), "simplex");
  EXPECT_EQ(j.at("worst_index"), 15);
  EXPECT_EQ(j.at("worst_cell"), 16);
  EXPECT_EQ(j.at("worst_value"), -17.5);  // binary fractions: exact through the text
  EXPECT_EQ(j.at("worst_ratio"), 18.25);
  EXPECT_EQ(j.at("max_relative_error"), 19.125);
  EXPECT_EQ(j.at("fraction"), 0.375);
  EXPECT_EQ(keys(j).size(), 16u) << j.dump();  // one key per field, no more

  // Through text and back: the same document.
  EXPECT_EQ(nlohmann::json::parse(j.dump()), j);
}

TEST(CheckReport, NonFiniteNumbersAreNull) {
  CheckReport r;
  r.worst_ratio = INFINITY;
  r.worst_value = NAN;
  const nlohmann::json j = nlohmann::json::parse(to_json(r).dump());
  EXPECT_TRUE(j.at("worst_ratio").is_null());
  EXPECT_TRUE(j.at("worst_value").is_null());
  EXPECT_EQ(j.at("worst_index"), -1);  // none
}

TEST(CheckReport, SummaryNamesAFailingCheckAndItsWorstOffender) {
  CheckReport r = every_field_set();
  r.skipped = false;
  const std::string s = r.summary();
  EXPECT_EQ(s.find('\n'), std::string::npos) << s;  // one line
  EXPECT_EQ(s.rfind("the-check: FAIL, 11 checked, 12 failed", 0), 0u) << s;
  EXPECT_NE(s.find("inverted 14"), std::string::npos) << s;
  EXPECT_EQ(s.find("zero 0"), std::string::npos) << s;  // zero counters left out
  EXPECT_NE(s.find("worst: simplex 15: simplex 15 is upside down"), std::string::npos) << s;

  CheckReport ok;
  ok.name = "fine";
  ok.checked = 3;
  EXPECT_EQ(ok.summary(), "fine: PASS, 3 checked, 0 failed");
}

TEST(CheckReport, ATableCheckSummaryNamesTheBrokenCase) {
  LookupTable t = generate_table(make_cube(2), TableType::interval);
  std::uint64_t code = 0;
  while (t.entries[code].simplex_count() < 2) ++code;
  std::swap(t.entries[code].vertices[0], t.entries[code].vertices[1]);  // flip a simplex
  const CheckReport r = validate::check_entries(t);
  ASSERT_FALSE(r.passed);
  const std::string s = r.summary();
  EXPECT_EQ(s.rfind("entries: FAIL", 0), 0u) << s;
  EXPECT_NE(s.find("; worst: case " + std::to_string(t.code_of(code)) + ": "), std::string::npos)
      << s;
}

TEST(CheckReport, ConsistencyThicknessAndTableChecksWriteTheSameKeys) {
  const ConsistencyCheck consistency = check_total_volume(SimplexMesh4{}, 1.0, 1.0, "the unit box");
  const ThicknessReport thickness = check_finite(ThickTetMesh{});
  const validate::TableCheckReport table =
      validate::check_entries(generate_table(make_cube(2), TableType::interval));
  EXPECT_FALSE(consistency.passed);  // an empty mesh has no volume
  EXPECT_EQ(consistency.name, "volume");
  EXPECT_EQ(thickness.name, "finite");
  EXPECT_EQ(table.name, "entries");
  const auto k = keys(to_json(consistency));
  EXPECT_EQ(keys(to_json(thickness)), k);
  EXPECT_EQ(keys(to_json(table)), k);
  EXPECT_EQ(k, keys(to_json(CheckReport{})));
}

}  // namespace
}  // namespace tviv
