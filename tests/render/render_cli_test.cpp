// tviv render / tviv demo end to end: only the stages a scene names run (seen in the --json stage
// report), bad scenes fail with one line naming the key's path and leave no output, and the
// compared PT and reference images agree.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "tviv/render/draw_list.hpp"
#include "tviv/render/image.hpp"
#include "tviv/render/legend.hpp"
#include "tviv/render/scene.hpp"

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

// The covered pixels of an image (any channel above 0.02), outside rows [skip_y0, height).
struct Coverage {
  std::size_t pixels = 0;
  double centroid_x = 0, centroid_y = 0;  // of the pixel centres, in pixels from the top left
};
Coverage coverage(const tviv::render::ImageF& img, int skip_y0) {
  Coverage c;
  for (int y = 0; y < std::min(img.height, skip_y0); ++y)
    for (int x = 0; x < img.width; ++x) {
      const float* p = img.pixel(x, y);
      if (p[0] + p[1] + p[2] <= 0.02f) continue;
      ++c.pixels;
      c.centroid_x += x + 0.5, c.centroid_y += y + 0.5;
    }
  if (c.pixels) c.centroid_x /= double(c.pixels), c.centroid_y /= double(c.pixels);
  return c;
}

// Issue 16: without --effects a render draws the volume and nothing else (it failed with
// "effects: missing" before).
TEST(RenderCli, EffectsDefaultToTheVolumeAlone) {
  TempDir dir;
  const auto report = render_json(dir, "");
  ASSERT_FALSE(report.is_null());
  EXPECT_EQ(report["scene"]["effects"], nlohmann::json::array({"volume"}));
  const auto s = stages(report);
  EXPECT_TRUE(s.count("extract") && s.count("project") && s.count("render_volume"));
  for (const char* absent : {"boundaries", "render_boundaries", "priority_sort", "compare"})
    EXPECT_FALSE(s.count(absent)) << absent << " ran but no effect asked for it";
}

// Two identical steps of 17^3 nodes holding f = |x - 4| + |y - 4| + |z - 4|: the interval
// [0, 3] is the octahedron of radius 3 about node (4, 4, 4), near a corner of the grid's box
// [0, 16]^3. f is linear on every grid cell, so the extracted volume is that octahedron exactly
// whatever the cells' triangulation. Returns the .csv that lists the steps.
std::filesystem::path corner_octahedron(const TempDir& dir) {
  std::string values;
  for (int z = 0; z < 17; ++z)
    for (int y = 0; y < 17; ++y)
      for (int x = 0; x < 17; ++x) values += std::to_string(std::abs(x - 4) + std::abs(y - 4) + std::abs(z - 4)) + " ";
  const std::string vtk = "# vtk DataFile Version 3.0\noctahedron\nASCII\nDATASET STRUCTURED_POINTS\n"
                          "DIMENSIONS 17 17 17\nORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 4913\n"
                          "SCALARS f float 1\nLOOKUP_TABLE default\n" + values + "\n";
  tviv::test::write_text(dir / "o0.vtk", vtk);
  tviv::test::write_text(dir / "o1.vtk", vtk);
  tviv::test::write_text(dir / "octahedron.csv", "Time,FILE\n0,o0.vtk\n1,o1.vtk\n");
  return dir / "octahedron.csv";
}

// Issue 16: the default framing centres what is drawn. The octahedron is centrally symmetric
// about its box's centre, which the volume framing maps to the image centre, so under an
// orthographic camera its covered pixels are symmetric about the image centre up to the
// rasteriser's tie rule on boundary pixels (well under a pixel on the centroid); N = 2 pixels
// allows that and the camera's float rounding. The grid framing puts the octahedron's centre
// (4, 4, 4) of the box [0, 16]^3 far off the image centre (tens of pixels at 96^2, asserted
// so that the test could fail); --frame grid still gives that fixed view.
TEST(RenderCli, DefaultFramingCentresWhatIsDrawn) {
  TempDir dir;
  const auto data = corner_octahedron(dir);
  auto drawn = [&](const std::string& flags) {
    const auto out = dir / "o.png";
    const auto r = run_tviv("render --data '" + data.string() + "' --interval 0 3 --effects volume --size 96 96 --quiet -o '" +
                            out.string() + "' " + flags);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return coverage(tviv::render::read_png(out), 96);
  };
  const Coverage centred = drawn(""), grid = drawn("--frame grid");
  std::printf("centroid of covered pixels: default (%.2f, %.2f) of %zu, --frame grid (%.2f, %.2f) of %zu\n",
              centred.centroid_x, centred.centroid_y, centred.pixels, grid.centroid_x,
              grid.centroid_y, grid.pixels);
  ASSERT_GT(centred.pixels, 0u);
  ASSERT_GT(grid.pixels, 0u);
  constexpr double kN = 2.0;
  EXPECT_LE(std::hypot(centred.centroid_x - 48.0, centred.centroid_y - 48.0), kN);
  EXPECT_GT(std::hypot(grid.centroid_x - 48.0, grid.centroid_y - 48.0), 5 * kN);
  EXPECT_GT(centred.pixels, 2 * grid.pixels) << "what is drawn should fill more of the view";
}

// Issue 16: the time colour legend. The ramp's two steps take the paper's colours, green at
// t1 and red at t2 (mixing to yellow halfway), so the bar reads green at its left end, yellow
// in the middle and red at its right end. Each column stands for the time at its centre: the
// colour can be off those by at most one column's change, 2 / (bar width) per channel, plus the
// 8-bit rounding (0.5 / 255). Without --legend the image is the same everywhere outside the
// legend's box and has no bar.
TEST(RenderCli, LegendShowsTheTimeColoursAndOnlyWhenAsked) {
  TempDir dir;
  auto render = [&](const std::string& name, const std::string& flags) {
    const auto r = run_tviv("render --data synthetic:ramp --interval 8 12 --effects volume --size 96 96 --quiet -o '" +
                            (dir / name).string() + "' " + flags);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return tviv::render::read_png(dir / name);
  };
  const auto with = render("with.png", "--legend"), without = render("without.png", "");
  const tviv::render::LegendLayout l = tviv::render::legend_layout(96, 96);
  ASSERT_LT(l.bar_x0, l.bar_x1);
  const double tolerance = 2.0 / double(l.bar_x1 - l.bar_x0) + 0.5 / 255 + 1e-6;
  const int row = (l.bar_y0 + l.bar_y1) / 2, mid = (l.bar_x0 + l.bar_x1) / 2;
  struct Expect { int x; float rgb[3]; };
  for (const Expect& e : {Expect{l.bar_x0, {0, 1, 0}}, Expect{mid, {1, 1, 0}}, Expect{l.bar_x1 - 1, {1, 0, 0}}}) {
    SCOPED_TRACE("column " + std::to_string(e.x));
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(with.pixel(e.x, row)[c], e.rgb[c], tolerance);
      for (int y = l.bar_y0; y < l.bar_y1; ++y) EXPECT_EQ(with.pixel(e.x, y)[c], with.pixel(e.x, row)[c]);
    }
  }
  // The labels: white ink under the bar.
  std::size_t ink = 0;
  for (int y = l.text_y0; y < l.text_y1; ++y)
    for (int x = 0; x < 96; ++x) ink += with.pixel(x, y)[0] == 1.0f && with.pixel(x, y)[2] == 1.0f;
  EXPECT_GT(ink, 10u) << "no label drawn";
  // Absent without the option: no green-to-red bar, and both images equal outside the box.
  bool bar_without = true;
  for (const Expect& e : {Expect{l.bar_x0, {0, 1, 0}}, Expect{l.bar_x1 - 1, {1, 0, 0}}})
    for (int c = 0; c < 3; ++c) bar_without = bar_without && std::abs(without.pixel(e.x, row)[c] - e.rgb[c]) < 0.1;
  EXPECT_FALSE(bar_without) << "a bar without --legend";
  std::size_t differ = 0;
  for (int y = 0; y < l.box_y0; ++y)
    for (int x = 0; x < 96; ++x)
      for (int c = 0; c < 3; ++c) differ += with.pixel(x, y)[c] != without.pixel(x, y)[c];
  EXPECT_EQ(differ, 0u) << "the legend changed pixels outside its box";
}

// Issue 16: --quiet silences render (it printed "wrote X" on standard output).
TEST(RenderCli, QuietPrintsNothing) {
  TempDir dir;
  const auto r = run_tviv("render --data synthetic:ramp --interval 8 12 --effects volume --size 32 32 --quiet -o '" +
                          (dir / "q.png").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
  const auto loud = run_tviv("render --data synthetic:ramp --interval 8 12 --effects volume --size 32 32 -o '" +
                             (dir / "l.png").string() + "'");
  EXPECT_NE(loud.out.find("wrote"), std::string::npos) << "without --quiet it says where";
}

// The median over covered pixels of the brightest channel.
double median_brightness(const tviv::render::ImageF& img, int skip_y0) {
  std::vector<float> v;
  for (int y = 0; y < std::min(img.height, skip_y0); ++y)
    for (int x = 0; x < img.width; ++x) {
      const float* p = img.pixel(x, y);
      if (p[0] + p[1] + p[2] > 0.02f) v.push_back(std::max({p[0], p[1], p[2]}));
    }
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Issue 16: maximum intensity was nearly black (its auto tau was chosen for the sum of the
// depths along a ray, several times the largest one tetrahedron gives: 9 times on the
// viscous-fingers scene). The auto rule brings the median covered pixel to opacity 0.85
// (D = 1.9); halfway between the ramp's green and red (0.5, 0.5, 0) a channel then shows
// 1 - exp(-0.95) = 0.61, so the median pixel's brightest channel is about 0.6; 0.4 leaves room
// for the colours' spread. Before: 0.10.
TEST(RenderCli, MaximumIntensityIsReadable) {
  TempDir dir;
  const auto r = run_tviv("render --data synthetic:ramp --interval 8 12 --size 96 96 --quiet "
                          "--effects volume,maximum_intensity -o '" + (dir / "mip.png").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double median = median_brightness(tviv::render::read_png(dir / "mip.png"), 96);
  std::printf("maximum intensity: median covered pixel's brightest channel %.3f\n", median);
  EXPECT_GT(median, 0.4);
}

// Hue classes of covered pixels bright enough to have one (brightest channel > 0.1): white
// (saturation < 0.25) or one of six 60-degree sectors centred on red, yellow, green, cyan,
// blue, magenta.
std::map<std::string, std::size_t> hue_classes(const tviv::render::ImageF& img, int skip_y0) {
  static const char* kSectors[] = {"red", "yellow", "green", "cyan", "blue", "magenta"};
  std::map<std::string, std::size_t> n;
  for (int y = 0; y < std::min(img.height, skip_y0); ++y)
    for (int x = 0; x < img.width; ++x) {
      const float* p = img.pixel(x, y);
      const float hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
      if (hi <= 0.1f) continue;
      if ((hi - lo) / hi < 0.25f) { ++n["white"]; continue; }
      const float d = hi - lo;
      float h = hi == p[0] ? std::fmod((p[1] - p[2]) / d + 6.0f, 6.0f)
                : hi == p[1] ? (p[2] - p[0]) / d + 2.0f : (p[0] - p[1]) / d + 4.0f;  // in sectors
      ++n[kSectors[int(std::floor(h + 0.5f)) % 6]];
    }
  return n;
}

// Issue 16: the bundled scenes show motion: early and late times in different colours, so at
// least two hue classes each hold 5 % of the covered pixels (a volume that stays put is one
// colour: the viscous-fingers steps 1-2 are 99 % yellow, bench/RESULTS.md). The scenes on
// synthetic data run here (at 96^2 and 24^3 nodes, above the legend's box); the viscous-fingers ones take
// longer than a test may (measured in bench/RESULTS.md, Session 7: pictures).
TEST(RenderCli, BundledSyntheticScenesShowMotion) {
  TempDir dir;
  std::size_t checked = 0;
  const tviv::render::LegendLayout l = tviv::render::legend_layout(96, 96);
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(TVIV_TEST_SOURCE_DIR) / "render" / "scenes")) {
    const auto scene = tviv::render::read_scene_file(e.path());
    if (scene.data.size() != 1 || scene.data[0].rfind("synthetic:", 0) != 0) continue;
    SCOPED_TRACE(e.path().filename().string());
    const auto out = dir / (e.path().stem().string() + ".png");
    // At 24^3 nodes (the same motion, sampled coarser) to keep the test short.
    const auto r = run_tviv("render '" + e.path().string() + "' --size 96 96 --synth-dims 24 24 24 --quiet -o '" +
                            out.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto img = tviv::render::read_png(out);
    const auto classes = hue_classes(img, scene.legend ? l.box_y0 : 96);
    std::size_t total = 0, large = 0;
    for (const auto& [name, n] : classes) total += n;
    std::string seen;
    for (const auto& [name, n] : classes) {
      large += n >= total / 20;
      seen += name + " " + std::to_string(n) + ", ";
    }
    std::printf("%s: %s\n", e.path().filename().c_str(), seen.c_str());
    EXPECT_GE(large, 2u) << seen;
    ++checked;
  }
  EXPECT_GE(checked, 1u) << "no bundled scene on synthetic data";
}

// Issue 16: --quiet silences the demo (it printed "wrote ..." on standard output), and the demo
// draws with the default variant (its scene named "exact"), as a user's scene would.
TEST(DemoCli, WritesAReadablePngQuietlyWithTheDefaultVariant) {
  TempDir dir;
  const auto r = run_tviv("demo --quiet -o '" + (dir / "demo").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "") << "--quiet should silence the demo";
  EXPECT_EQ(r.err, "");
  const auto scene = tviv::render::read_scene_file(dir / "demo" / "demo-scene.json");
  EXPECT_EQ(scene.variant, tviv::render::Scene{}.variant)
      << "the demo uses " << to_string(scene.variant);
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
