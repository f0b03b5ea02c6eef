// tviv render / tviv demo end to end: only the stages a scene names run (seen in the --json stage
// report), bad scenes fail with one line naming the key's path and leave no output, and the
// compared PT and reference images agree.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "tviv/render/image.hpp"

namespace {

// ctest passes only the first variable of the ENVIRONMENT list (tests/CMakeLists.txt); when
// TVIV_BIN is missing, use the tviv built beside this test (build/tests/.. -> build/apps/tviv).
const bool kBinSet = [] {
  if (!std::getenv("TVIV_BIN")) {
    const auto self = std::filesystem::read_symlink("/proc/self/exe");
    const auto bin = self.parent_path().parent_path() / "apps" / "tviv";
    setenv("TVIV_BIN", bin.c_str(), 0);
  }
  return true;
}();

using tviv::test::run_tviv;
using tviv::test::TempDir;

std::set<std::string> stages(const nlohmann::json& report) {
  std::set<std::string> s;
  for (const auto& st : report["stages"]) s.insert(st["name"].get<std::string>());
  return s;
}

nlohmann::json render_json(const TempDir& dir, const std::string& flags) {
  const auto r = run_tviv("render --data synthetic:ramp --interval 8 12 --size 96 96 -o '" +
                          (dir / "out.png").string() + "' --json --quiet " + flags);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  return nlohmann::json::parse(r.out);
}

TEST(RenderCli, VolumeOnlyRunsNoBoundaryOrReferenceStage) {
  TempDir dir;
  const auto report = render_json(dir, "--effects volume");
  const auto s = stages(report);
  EXPECT_TRUE(s.count("extract") && s.count("project") && s.count("render_volume"));
  for (const char* absent : {"boundaries", "render_boundaries", "priority_sort",
                             "reference_render_volume", "compare"})
    EXPECT_FALSE(s.count(absent)) << absent << " ran but the scene did not ask for it";
  const auto img = tviv::render::read_png(dir / "out.png");
  EXPECT_EQ(img.width, 96);
  double sum = 0;
  for (float v : img.data) sum += v;
  EXPECT_GT(sum, 96 * 96 * 0.5) << "image is nearly black";
}

// Issue 14's whole-run preview: the volume as the nodes' time in the interval, without a table,
// an extraction or a projection, and named approximate in the report.
TEST(RenderCli, PreviewRunsNoExtractionAndSaysItIsApproximate) {
  TempDir dir;
  const auto report = render_json(dir, "--effects volume,preview");
  const auto s = stages(report);
  EXPECT_TRUE(s.count("preview") && s.count("render_volume"));
  for (const char* absent : {"table", "extract", "project", "boundaries"})
    EXPECT_FALSE(s.count(absent)) << absent << " ran for a preview";
  bool named = false;
  for (const auto& st : report["stages"])
    if (st["name"] == "preview") named = st["detail"].get<std::string>().find("APPROXIMATE") == 0;
  EXPECT_TRUE(named) << report["stages"].dump();
  EXPECT_TRUE(report["counts"].contains("approximate"));
  const auto img = tviv::render::read_png(dir / "out.png");
  double sum = 0;
  for (float v : img.data) sum += v;
  EXPECT_GT(sum, 96 * 96 * 0.5) << "image is nearly black";
  // The preview draws the volume alone.
  const auto bad = run_tviv("render --data synthetic:ramp --interval 8 12 --size 96 96 -o '" +
                            (dir / "bad.png").string() + "' --quiet --effects volume,preview,boundary_surfaces");
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find("preview"), std::string::npos) << bad.err;
}

TEST(RenderCli, BoundaryEffectsRunTheirStagesOnly) {
  TempDir dir;
  auto s = stages(render_json(dir, "--effects volume,boundary_surfaces"));
  EXPECT_TRUE(s.count("boundaries") && s.count("render_volume"));
  EXPECT_FALSE(s.count("priority_sort") || s.count("render_boundaries"));
  s = stages(render_json(dir, "--effects volumetric_boundaries,priority_sort"));
  EXPECT_TRUE(s.count("boundaries") && s.count("render_boundaries") && s.count("priority_sort"));
  EXPECT_FALSE(s.count("project")) << "no volume effect: the 4-simplices need no projection";
  EXPECT_FALSE(s.count("render_volume"));
}

TEST(RenderCli, CompareReportsSmallErrorForExactVariant) {
  TempDir dir;
  const auto report = render_json(dir, "--effects volume --compare");
  const auto s = stages(report);
  EXPECT_TRUE(s.count("reference_render_volume") && s.count("compare"));
  ASSERT_TRUE(report.contains("metrics"));
  // Display values (1 - e^-D per channel): the exact variant's bound from pt_accuracy_test.
  EXPECT_LE(report["metrics"]["max_abs"].get<double>(), 1e-3);
  EXPECT_TRUE(std::filesystem::exists(dir / "out_reference.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out_diff.png"));
}

// Viscous fingers 1-2 with the grid's Origin moved to (2^30, 2^30, 0): the PT image must agree
// with the reference as well as at the origin (float world coordinates made it black: PSNR
// 9.6 dB). The two runs see the same field on a translated grid, so their errors are of the
// same size; 6 dB (a factor 2 in RMSE) leaves room for the different rounding of the two.
TEST(RenderCli, ViscousFingersFarFromTheOriginCompareAsAtTheOrigin) {
  const char* steps[] = {"viscous-fingers/001_density_001_064_2.0.vti",
                         "viscous-fingers/002_density_002_064_2.0.vti"};
  for (const char* step : steps) TVIV_REQUIRE_DATA(step);
  TempDir dir;
  std::string at_origin, far_away;
  for (const char* step : steps) {
    const std::filesystem::path in = tviv::test::data_dir() / step;
    std::string text = tviv::test::read_text(in);
    const std::string origin = "Origin=\"0 0 0\"";
    const auto at = text.find(origin);
    ASSERT_NE(at, std::string::npos) << in;
    text.replace(at, origin.size(), "Origin=\"1073741824 1073741824 0\"");
    const std::filesystem::path out = dir / in.filename().string();
    tviv::test::write_text(out, text);
    at_origin += " '" + in.string() + "'";
    far_away += " '" + out.string() + "'";
  }
  auto compare = [&](const std::string& data, const std::string& name) {
    const auto r = run_tviv("render --data" + data + " --interval 20 40 --effects volume --size 128 128 -o '" +
                            (dir / name).string() + "' --compare --json --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out)["metrics"] : nlohmann::json();
  };
  const auto near = compare(at_origin, "origin.png"), far = compare(far_away, "far.png");
  ASSERT_FALSE(near.is_null() || far.is_null());
  std::printf("PT vs reference PSNR: at the origin %.1f dB, at 2^30 %.1f dB\n",
              near["psnr_db"].get<double>(), far["psnr_db"].get<double>());
  EXPECT_GE(far["psnr_db"].get<double>(), near["psnr_db"].get<double>() - 6.0);
  EXPECT_LE(far["max_abs"].get<double>(), 2 * near["max_abs"].get<double>() + 1e-3);
}

std::string stage_detail(const nlohmann::json& report, const std::string& name) {
  for (const auto& st : report["stages"])
    if (st["name"] == name) return st.value("detail", std::string());
  return {};
}

TEST(RenderCli, VariantAndClassificationFlagsReachTheRenderer) {
  TempDir dir;
  EXPECT_EQ(stage_detail(render_json(dir, "--effects volume"), "render_volume"),
            "additive, ray, geometry_shader");  // the documented defaults (scene.hpp)
  EXPECT_EQ(stage_detail(render_json(dir, "--effects volume --variant exact --classification cpu"),
                         "render_volume"),
            "additive, exact, cpu");
  const auto bad = run_tviv("render --data synthetic:ramp --interval 8 12 --classification gpu -o '" +
                            (dir / "bad.png").string() + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(tviv::test::count_lines(bad.err), 1) << bad.err;
  EXPECT_NE(bad.err.find("classification"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.png"));
}

// The ramp's interval [8, 12] is a slab of its grid: framed on the volume it covers more of the
// image than framed on the grid's box.
TEST(RenderCli, FrameVolumeFillsMoreOfTheImageThanFrameGrid) {
  TempDir dir;
  auto covered = [&](const std::string& frame) {
    const auto r = run_tviv("render --data synthetic:ramp --interval 8 12 --size 96 96 --effects volume "
                            "--quiet --frame " + frame + " -o '" + (dir / (frame + ".png")).string() + "'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const auto img = tviv::render::read_png(dir / (frame + ".png"));
    std::size_t n = 0;
    for (std::size_t p = 0; p < img.pixel_count(); ++p)
      n += img.data[p * 4] + img.data[p * 4 + 1] + img.data[p * 4 + 2] > 0.02;
    return n;
  };
  const std::size_t grid = covered("grid"), volume = covered("volume");
  std::printf("covered pixels: frame grid %zu, frame volume %zu (of %d)\n", grid, volume, 96 * 96);
  EXPECT_GT(grid, 0u);
  EXPECT_GT(double(volume), 1.3 * double(grid));
}

// A small series as legacy VTK files in `dir`: `steps` steps of 5^3 nodes, f = x + y + z - k at
// step k (and `bad_step`, if given, truncated). Returns the .csv that lists them.
std::filesystem::path small_series(const TempDir& dir, int steps, int bad_step = -1) {
  const std::string head = "# vtk DataFile Version 3.0\nstep\nASCII\nDATASET STRUCTURED_POINTS\n"
                           "DIMENSIONS 5 5 5\nORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 125\n"
                           "SCALARS f float 1\nLOOKUP_TABLE default\n";
  std::string csv = "Time,FILE\n";
  for (int k = 0; k < steps; ++k) {
    std::string values;
    const int count = k == bad_step ? 60 : 125;
    for (int n = 0; n < count; ++n) values += std::to_string(n % 5 + n / 5 % 5 + n / 25 - k) + " ";
    const std::string name = "s" + std::to_string(k) + (k == bad_step ? "-truncated" : "") + ".vtk";
    tviv::test::write_text(dir / name, head + values + "\n");
    csv += std::to_string(k) + "," + name + "\n";
  }
  const auto file = dir / (bad_step >= 0 ? "bad.csv" : "series.csv");
  tviv::test::write_text(file, csv);
  return file;
}

// Issue 14: every step of the series by default, as tviv extract (4 steps: three pairs,
// streamed one after the other); --steps takes fewer.
TEST(RenderCli, TakesEveryStepUnlessToldOtherwise) {
  TempDir dir;
  const auto data = small_series(dir, 4);
  auto report = [&](const std::string& flags) {
    const auto r = run_tviv("render --data '" + data.string() + "' --interval 3 6 --effects volume --size 32 32 -o '" +
                            (dir / "b.png").string() + "' --json --quiet " + flags);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  };
  const auto all = report(""), two = report("--steps 1:2");
  ASSERT_FALSE(all.is_null() || two.is_null());
  EXPECT_EQ(all["counts"]["pairs"], 3);
  EXPECT_EQ(two["counts"]["pairs"], 1);
  EXPECT_GT(all["counts"]["simplices"].get<double>(), two["counts"]["simplices"].get<double>());
  EXPECT_FALSE(all["scene"].contains("steps")) << "the saved scene should mean every step";
}

// A step in the middle that cannot be read: exit 2, one line naming that step's file, no image,
// whether it is met while streaming (frame grid: the first pair is drawn before it) or by the
// volume framing's scan (frame volume).
TEST(RenderCli, UnreadableMiddleStepIsExitTwoNamingItAndNoImage) {
  TempDir dir;
  // The same series without the bad step renders (the run fails for that step alone).
  const auto good = run_tviv("render --data '" + small_series(dir, 4).string() +
                             "' --interval 3 6 --effects volume --size 32 32 --quiet -o '" +
                             (dir / "good.png").string() + "'");
  ASSERT_EQ(good.exit_code, 0) << good.err;
  const auto bad = small_series(dir, 4, 2);
  for (const char* frame : {"grid", "volume"}) {
    SCOPED_TRACE(frame);
    const auto r = run_tviv("render --data '" + bad.string() +
                            "' --interval 3 6 --effects volume --size 32 32 --quiet --frame " + frame +
                            " -o '" + (dir / "x.png").string() + "'");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(tviv::test::count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("s2-truncated.vtk"), std::string::npos) << r.err;
    for (const auto& e : std::filesystem::directory_iterator(dir.path()))
      EXPECT_EQ(e.path().filename().string().rfind("x.png", 0), std::string::npos) << e.path();
  }
}

TEST(RenderCli, BadSceneIsOneLineNamingThePathAndWritesNothing) {
  TempDir dir;
  tviv::test::write_text(dir / "bad.json",
                         R"({"data": "synthetic:ramp", "interval": [8, 12],
                             "camera": {"projection": "fisheye"}, "effects": ["volume"]})");
  const auto r = run_tviv("render '" + (dir / "bad.json").string() + "' -o '" +
                          (dir / "out.png").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(tviv::test::count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("bad.json"), std::string::npos);
  EXPECT_NE(r.err.find("camera.projection"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "out.png"));

  const auto r2 = run_tviv("render --data synthetic:ramp --interval 12 8 --effects volume -o '" +
                           (dir / "out.png").string() + "'");
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_NE(r2.err.find("interval"), std::string::npos) << r2.err;
  const auto r3 = run_tviv("render --data synthetic:ramp --interval 8 12 --effects glow -o '" +
                           (dir / "out.png").string() + "'");
  EXPECT_EQ(r3.exit_code, 2);
  EXPECT_NE(r3.err.find("effects[0]"), std::string::npos) << r3.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.png"));
}

TEST(DemoCli, WritesAReadablePngAndSaysWhere) {
  TempDir dir;
  const auto r = run_tviv("demo --quiet -o '" + (dir / "demo").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find((dir / "demo" / "demo.png").string()), std::string::npos) << r.out;
  const auto img = tviv::render::read_png(dir / "demo" / "demo.png");
  // Readable: both time colours present (green at t1, red at t2).
  double red = 0, green = 0;
  for (std::size_t p = 0; p < img.pixel_count(); ++p) {
    red += img.data[p * 4 + 0];
    green += img.data[p * 4 + 1];
  }
  EXPECT_GT(red, 200.0);
  EXPECT_GT(green, 200.0);
}

}  // namespace
