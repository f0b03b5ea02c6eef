// A scene's "data" is read as --data is (docs/scene-format.md): a synthetic name is the field,
// not a file ("data": "ramp" looked for render/scenes/ramp before); a relative path is looked
// for beside the scene, then in the working directory, then in the data folder, so a bundled
// scene copied elsewhere still renders (it named "../../../shared/data/..." relative to
// render/scenes/ before, and failed once copied); one found nowhere is one error line naming
// the three places.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "tviv/core/io.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;
using test::run_tviv;
using test::TempDir;

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

fs::path source_dir() { return fs::path(std::getenv("TVIV_SOURCE_DIR")); }

TEST(SceneData, ABundledSceneCopiedElsewhereRenders) {
  TVIV_REQUIRE_DATA("viscous-fingers/data.csv");
  TempDir dir;
  fs::copy_file(source_dir() / "render" / "scenes" / "vf_1_2_volume.json", dir / "copy.json");
  // The working directory is the test's, neither the scene's folder nor the data folder.
  const auto r = run_tviv("render " + quoted(dir / "copy.json") +
                          " --size 24 24 --interval 35 36 --quiet --json -o " + quoted(dir / "copy.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "copy.png"));
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const std::string used = j["scene"]["data"][0].get<std::string>();
  EXPECT_EQ(fs::canonical(used), fs::canonical(test::data_file("viscous-fingers/data.csv"))) << used;
  EXPECT_GT(j["counts"]["simplices"].get<std::uint64_t>(), 0u);
}

TEST(SceneData, ASyntheticNameIsTheFieldAsOnTheCommandLine) {
  TempDir dir;
  for (const char* data : {"ramp", "synthetic:ramp"}) {
    SCOPED_TRACE(data);
    test::write_text(dir / "s.json", std::string(R"({"data": ")") + data +
                                         R"(", "interval": [8, 12], "effects": ["volume"]})");
    const auto r = run_tviv("render " + quoted(dir / "s.json") + " --size 24 24 --quiet --json -o " +
                            quoted(dir / "s.png"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["scene"]["data"][0].get<std::string>(), data);
  }
}

TEST(SceneData, ARelativePathIsFoundBesideTheSceneFirst) {
  TempDir dir;
  fs::create_directories(dir / "scenes");
  std::vector<std::vector<double>> fields;
  for (int k = 0; k < 2; ++k) {
    std::vector<double> v;
    for (int n = 0; n < 27; ++n) v.push_back(n % 3 + 0.5 * k);
    fields.push_back(v);
  }
  write_series(dir / "scenes" / "s.pvd",
               make_in_memory_series(RegularGrid{{3, 3, 3}, {0, 0, 0}, {1, 1, 1}}, {0, 1}, fields, "f"));
  test::write_text(dir / "scenes" / "scene.json",
                   R"({"data": "s.pvd", "interval": [0.5, 1.5], "effects": ["volume"]})");
  const auto r = run_tviv("render " + quoted(dir / "scenes" / "scene.json") +
                          " --size 16 16 --quiet --json -o " + quoted(dir / "out.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["scene"]["data"][0].get<std::string>(),
            (dir / "scenes" / "s.pvd").string());
}

TEST(SceneData, APathFoundNowhereIsOneLineNamingWhereItWasLookedFor) {
  TempDir dir;
  test::write_text(dir / "s.json",
                   R"({"data": "nowhere/x.vti", "interval": [0, 1], "effects": ["volume"]})");
  const auto r = run_tviv("render " + quoted(dir / "s.json") + " -o " + quoted(dir / "s.png"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
  for (const std::string part : {(dir / "s.json").string(), std::string("nowhere/x.vti"),
                                 "scene's folder (" + dir.path().string() + ")",
                                 std::string("working directory"), std::string("data folder")})
    EXPECT_NE(r.err.find(part), std::string::npos) << part << " in " << r.err;
  EXPECT_FALSE(fs::exists(dir / "s.png"));
}

}  // namespace
}  // namespace tviv
