#include "cli_spelling.hpp"

#include <algorithm>

namespace tviv::cli {
namespace {

// Optimal string alignment distance (Levenshtein plus adjacent transpositions): "alhpa" is one
// edit from "alpha".
std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::string command_path(const CLI::App* app) {
  std::string path;
  for (const CLI::App* a = app; a; a = a->get_parent())
    if (a->get_parent()) path = a->get_name() + (path.empty() ? "" : " " + path);
  return path.empty() ? "tviv" : "tviv " + path;
}

std::vector<std::string> long_names(const CLI::App* app) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app->get_options())
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
  return names;
}

bool known_option(CLI::App* app, const std::string& name) {
  for (CLI::App* a = app; a; a = a->get_parent())
    if (a->get_option_no_throw(name)) return true;
  return false;
}

}  // namespace

std::optional<std::string> closest_name(const std::string& typed,
                                        const std::vector<std::string>& candidates) {
  std::optional<std::string> best, prefixed;
  std::size_t best_distance = std::max<std::size_t>(1, typed.size() / 3) + 1, starting = 0;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(typed, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
    if (c.size() > typed.size() && c.compare(0, typed.size(), typed) == 0) {
      ++starting;
      prefixed = c;
    }
  }
  if (best) return best;
  if (starting == 1) return prefixed;
  return std::nullopt;
}

std::string unknown_option_message(CLI::App& app, int argc, const char* const* argv) {
  CLI::App* current = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--") break;
    if (word.size() > 2 && word.compare(0, 2, "--") == 0) {
      const std::string name = word.substr(0, word.find('='));
      if (known_option(current, name)) continue;
      std::string line = command_path(current) + ": unknown option " + name;
      // Without the leading "--", so that "-alpha" and "alpha" count as near "--alpha" too.
      std::vector<std::string> bare;
      for (const std::string& l : long_names(current)) bare.push_back(l.substr(2));
      if (const auto near = closest_name(name.substr(2), bare)) line += " (did you mean --" + *near + "?)";
      return line + " (see " + command_path(current) + " --help)";
    }
    if (word.empty() || word[0] == '-') continue;
    for (CLI::App* sub : current->get_subcommands({}))
      if (sub->check_name(word)) {
        current = sub;
        break;
      }
  }
  return "";
}

std::string unknown_command_message(const CLI::App& app, const std::string& word) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) {
    if (sub->check_name(word)) return "";
    names.push_back(sub->get_name());
  }
  std::string line = "unknown command '" + word + "'";
  if (const auto near = closest_name(word, names)) line += " (did you mean " + *near + "?)";
  return line + " (see --help)";
}

}  // namespace tviv::cli
