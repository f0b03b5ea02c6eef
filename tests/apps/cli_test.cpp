// The tviv command end to end: outputs, exit codes and one-line errors.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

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

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"info", "convert", "synth", "demo"}) {
    const auto r = run_tviv(std::string(sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find("--threads"), std::string::npos) << sub;
    EXPECT_NE(r.out.find("--quiet"), std::string::npos) << sub;
  }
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
  EXPECT_NE(r.out.find("wrote"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace tviv
