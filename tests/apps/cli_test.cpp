// The tviv command end to end: outputs, exit codes and one-line errors.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;
using test::run_tviv;

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// A bad-input run: exit 2, nothing on stdout, exactly one line on stderr naming `needle`.
void expect_one_line_error(const test::CommandResult& r, const std::string& needle) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
}

// The subcommand names of a CLI11 help text (its "Subcommands:" section: one indented name per
// line; continuation lines of long descriptions are indented further).
std::vector<std::string> subcommands_in_help(const std::string& help) {
  std::vector<std::string> names;
  std::istringstream in(help);
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("Subcommands:", 0) == 0) {
      inside = true;
    } else if (inside && line.size() > 2 && line.rfind("  ", 0) == 0 && line[2] != ' ') {
      names.push_back(line.substr(2, line.find(' ', 2) - 2));
    } else if (inside && !line.empty() && line[0] != ' ') {
      inside = false;
    }
  }
  return names;
}

// Does a help text list the option `name` (e.g. "--json", or "-o" of "-o,--output TEXT")?
bool help_names(const std::string& help, const std::string& name) {
  return std::regex_search(help, std::regex("(^|[\\s,])" + name + "([\\s,=]|$)"));
}

// The command table of README.md: command path ("info", "table generate", ...) -> the options
// its row names in code spans. This is the documentation a user reads, written independently of
// the program's help: the test checks that the two agree.
std::map<std::string, std::set<std::string>> documented_commands() {
  const char* src = std::getenv("TVIV_SOURCE_DIR");
  std::istringstream readme(test::read_text(fs::path(src ? src : ".") / "README.md"));
  std::map<std::string, std::set<std::string>> commands;
  const std::regex code_span("`([^`]*)`"), option("(^|[\\s\\[(])(--?[a-z][a-z0-9-]*)");
  std::string line;
  while (std::getline(readme, line)) {
    if (line.rfind("| `tviv ", 0) != 0) continue;
    std::vector<std::string> spans;
    for (std::sregex_iterator m(line.begin(), line.end(), code_span), end; m != end; ++m)
      spans.push_back((*m)[1]);
    std::istringstream usage(spans.front());
    std::string tviv, command, next;
    usage >> tviv >> command >> next;
    std::set<std::string> options;
    for (const std::string& span : spans)
      for (std::sregex_iterator m(span.begin(), span.end(), option), end; m != end; ++m)
        options.insert((*m)[2]);
    if (next.find("\\|") != std::string::npos) {  // "table generate\|info\|...": a group
      std::istringstream group(std::regex_replace(next, std::regex("\\\\\\|"), " "));
      for (std::string sub; group >> sub;) commands[command + " " + sub] = options;
    } else {
      commands[command] = options;
    }
  }
  return commands;
}

// Every command and subcommand, found from the program's own help (so a new one is covered
// without editing this test): `--help` exits 0 and names the options every command takes, the
// commands are the ones README.md documents, and each help names the options its README row
// mentions.
TEST(Cli, HelpOnEveryCommandAndSubcommand) {
  const auto documented = documented_commands();
  ASSERT_FALSE(documented.empty()) << "no command table in README.md";
  const auto top = run_tviv("--help");
  ASSERT_EQ(top.exit_code, 0) << top.err;
  std::vector<std::string> pending = subcommands_in_help(top.out);
  ASSERT_GE(pending.size(), 10u) << top.out;  // the ten commands of apps/tviv/main.cpp
  std::set<std::string> leaves;
  while (!pending.empty()) {
    const std::string command = pending.back();
    pending.pop_back();
    SCOPED_TRACE(command);
    const auto r = run_tviv(command + " --help");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("Usage:"), std::string::npos) << r.out;
    EXPECT_TRUE(help_names(r.out, "--help")) << r.out;
    const auto subs = subcommands_in_help(r.out);
    for (const std::string& sub : subs) pending.push_back(command + " " + sub);
    if (!subs.empty()) continue;  // a group: its subcommands take the options
    leaves.insert(command);
    for (const char* common : {"--threads", "--quiet"})  // README: every subcommand takes them
      EXPECT_TRUE(help_names(r.out, common)) << common << " missing from\n" << r.out;
    if (const auto d = documented.find(command); d != documented.end())
      for (const std::string& opt : d->second)
        EXPECT_TRUE(help_names(r.out, opt)) << "README names " << opt << "; help:\n" << r.out;
  }
  std::string listed;
  for (const std::string& leaf : leaves) listed += " [" + leaf + "]";
  std::printf("%zu commands:%s\n", leaves.size(), listed.c_str());
  std::set<std::string> documented_names;
  for (const auto& [name, options] : documented) documented_names.insert(name);
  EXPECT_EQ(leaves, documented_names) << "the commands of tviv --help and of README.md differ";
  EXPECT_TRUE(leaves.count("table sample")) << "subcommands must be found too";
}

TEST(Cli, UnknownCommandAndBadOptionsExit2) {
  expect_one_line_error(run_tviv("frobnicate"), "frobnicate");
  expect_one_line_error(run_tviv("info --threads -3 x.vti"), "threads");
}

TEST(Cli, InfoJsonOnViscousFingersStep1) {
  TVIV_REQUIRE_DATA("viscous-fingers/001_density_001_064_2.0.vti");
  const auto r = run_tviv("info --json " +
                          quoted(test::data_file("viscous-fingers/001_density_001_064_2.0.vti")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["grid"], "regular");
  EXPECT_EQ(j["dims"], nlohmann::json::array({64, 64, 64}));
  EXPECT_EQ(j["steps"], 1);
  EXPECT_EQ(j["range"][0].get<double>(), 0.0);
  // The file's own RangeMax attribute says 76.763237 (printed to 8 significant digits).
  EXPECT_NEAR(j["range"][1].get<double>(), 76.763237, 5e-6);
}

TEST(Cli, InfoOnTheViscousFingersCsvSeries) {
  TVIV_REQUIRE_DATA("viscous-fingers/data.csv");
  const auto r = run_tviv("info --json " + quoted(test::data_file("viscous-fingers/data.csv")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["steps"], 8);
  EXPECT_NEAR(j["range"][1].get<double>(), 88.063179, 5e-6);  // step 8's RangeMax
}

TEST(Cli, InfoReadsTheCombustorAsCurvilinear) {
  TVIV_REQUIRE_DATA("plot3d-combustor/combq.bin");
  const auto spec = test::data_file("plot3d-combustor/combxyz.bin").string() + "+" +
                    test::data_file("plot3d-combustor/combq.bin").string();
  const auto r = run_tviv("info --json --array density '" + spec + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["grid"], "curvilinear");
  EXPECT_EQ(j["dims"], nlohmann::json::array({57, 33, 25}));
  std::vector<std::string> names;
  for (const auto& a : j["arrays"]) names.push_back(a["name"]);
  for (const char* q : {"density", "energy"})
    EXPECT_NE(std::find(names.begin(), names.end(), q), names.end()) << q;
}

TEST(Cli, TruncatedVtiExits2WithOneLineNamingTheFile) {
  TVIV_REQUIRE_DATA("viscous-fingers/001_density_001_064_2.0.vti");
  test::TempDir dir;
  const std::string whole =
      test::read_text(test::data_file("viscous-fingers/001_density_001_064_2.0.vti"));
  const fs::path cut = dir / "cut.vti";
  test::write_text(cut, whole.substr(0, whole.size() / 2));
  const auto r = run_tviv("info " + quoted(cut));
  expect_one_line_error(r, "cut.vti");
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(Cli, MissingFileExits2) {
  expect_one_line_error(run_tviv("info /no/such/file.vti"), "/no/such/file.vti");
}

TEST(Cli, SynthWritesASeriesThatInfoReadsBack) {
  test::TempDir dir;
  const fs::path pvd = dir / "ramp.pvd";
  const auto w = run_tviv("synth ramp --quiet -o " + quoted(pvd));
  ASSERT_EQ(w.exit_code, 0) << w.err;
  ASSERT_TRUE(fs::exists(pvd));
  const auto r = run_tviv("info --json " + quoted(pvd));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["dims"], nlohmann::json::array({20, 10, 10}));
  EXPECT_EQ(j["steps"], 2);
  // f = x + 4t on x in [0, 19], t in {0, 1}: range [0, 23].
  EXPECT_DOUBLE_EQ(j["range"][0].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["range"][1].get<double>(), 23.0);
}

TEST(Cli, SynthIntoAMissingFolderWritesNothing) {
  test::TempDir dir;
  const auto r = run_tviv("synth ramp -o " + quoted(dir / "nope" / "ramp.pvd"));
  expect_one_line_error(r, "nope");  // the missing folder
}

TEST(Cli, ConvertRewritesAVtsIdentically) {
  test::TempDir dir;
  ASSERT_EQ(run_tviv("synth tapered-cylinder --quiet -o " + quoted(dir / "cyl.pvd")).exit_code, 0);
  fs::path step0;
  for (const auto& e : fs::recursive_directory_iterator(dir.path()))
    if (e.path().extension() == ".vts" && e.path().string().find("0000") != std::string::npos)
      step0 = e.path();
  ASSERT_FALSE(step0.empty()) << "no step file written beside the .pvd";
  const auto c = run_tviv("convert --quiet " + quoted(step0) + " " + quoted(dir / "copy.vts"));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto a = nlohmann::json::parse(run_tviv("info --json " + quoted(step0)).out);
  const auto b = nlohmann::json::parse(run_tviv("info --json " + quoted(dir / "copy.vts")).out);
  EXPECT_EQ(a["range"], b["range"]);
  EXPECT_EQ(a["bounds"], b["bounds"]);
  EXPECT_EQ(a["nodes"], b["nodes"]);
}

TEST(Cli, DemoRunsOnTheEmbeddedDefault) {
  test::TempDir dir;
  const auto r = run_tviv("demo --quiet -o " + quoted(dir / "demo"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // --quiet: nothing printed; the image and its scene written all the same.
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_GT(std::filesystem::file_size(dir / "demo" / "demo.png"), 0u);
  EXPECT_GT(std::filesystem::file_size(dir / "demo" / "demo-scene.json"), 0u);
}

}  // namespace
}  // namespace tviv
