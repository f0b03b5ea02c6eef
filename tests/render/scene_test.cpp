// Scene JSON: what parses, and that every bad key or value is an InputError naming its path.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <typeinfo>

#include "../../fuzz/fuzz_scene_input.hpp"

#include "test_support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/render/scene.hpp"

namespace tviv::render {
namespace {

using nlohmann::json;

json minimal() {
  return json::parse(R"({"data": "synthetic:ramp", "interval": [1, 3], "effects": ["volume"]})");
}

TEST(Scene, MinimalSceneTakesDefaults) {
  const Scene s = parse_scene(minimal(), "s.json");
  EXPECT_EQ(s.data, std::vector<std::string>{"synthetic:ramp"});
  EXPECT_EQ(s.alpha, 1);
  EXPECT_EQ(s.beta, 3);
  EXPECT_TRUE(s.volume);
  EXPECT_FALSE(s.needs_boundaries());
  EXPECT_FALSE(s.reference);
  EXPECT_EQ(s.variant, PtVariant::ray);  // the documented default (scene.hpp)
  EXPECT_EQ(s.classification, PtClassification::geometry_shader);
  // Issue 16: what is drawn is centred by default (frame "grid" is asked for by name).
  EXPECT_EQ(s.camera.frame, Framing::volume);
  EXPECT_EQ(s.width, 512);
  EXPECT_FALSE(s.legend);
  // Every step of the series unless the scene names its steps (as tviv extract), also after a
  // round trip through JSON.
  EXPECT_TRUE(s.all_steps());
  EXPECT_FALSE(scene_to_json(s).contains("steps"));
  EXPECT_TRUE(parse_scene(scene_to_json(s), "again").all_steps());
  // Colours per step: with every step they are counted once the series is open; with named
  // steps when parsed. (Asserted here, not in a test of its own: this program runs under ASan.)
  json j = minimal();
  j["transfer"] = json::parse(R"({"colours": [[0,0,1],[0,1,0],[1,0,0]]})");
  const Scene all = parse_scene(j, "s.json");
  EXPECT_NO_THROW(check_scene_colours(all, 3));
  EXPECT_THROW(check_scene_colours(all, 2), InputError);
  j["steps"] = {1, 2};
  EXPECT_THROW(parse_scene(j, "s.json"), InputError);
}

// Issue 16: a scene that names no effects draws the volume and pays for nothing else (it failed
// with "effects: missing" before).
TEST(Scene, NoEffectsMeansTheVolumeAlone) {
  json j = minimal();
  j.erase("effects");
  const Scene s = parse_scene(j, "s.json");
  EXPECT_TRUE(s.volume);
  EXPECT_FALSE(s.needs_boundaries() || s.maximum_intensity || s.priority_sort || s.reference ||
               s.preview);
}

TEST(Scene, LegendIsSelectableAndRoundTrips) {
  json j = minimal();
  j["image"]["legend"] = true;
  const Scene s = parse_scene(j, "s.json");
  EXPECT_TRUE(s.legend);
  EXPECT_TRUE(parse_scene(scene_to_json(s), "again.json").legend);
}

TEST(Scene, FrameIsSelectableAndRoundTrips) {
  json j = minimal();
  j["camera"]["frame"] = "grid";
  const Scene s = parse_scene(j, "s.json");
  EXPECT_EQ(s.camera.frame, Framing::grid);
  EXPECT_EQ(parse_scene(scene_to_json(s), "again.json").camera.frame, Framing::grid);
}

TEST(Scene, ClassificationIsSelectableAndRoundTrips) {
  json j = minimal();
  j["classification"] = "cpu";
  const Scene s = parse_scene(j, "s.json");
  EXPECT_EQ(s.classification, PtClassification::cpu);
  EXPECT_EQ(parse_scene(scene_to_json(s), "again").classification, PtClassification::cpu);
  j["classification"] = "cpu_covering";
  EXPECT_EQ(parse_scene(j, "cov").classification, PtClassification::cpu_covering);
  EXPECT_EQ(parse_scene(scene_to_json(parse_scene(j, "cov")), "again").classification,
            PtClassification::cpu_covering);
}

TEST(Scene, EffectsNameWhichBoundaries) {
  json j = minimal();
  j["effects"] = json::parse(R"(["volume", {"boundary_surfaces": ["alpha_start", "beta_end"]},
      "volumetric_boundaries", "priority_sort", "reference", "maximum_intensity"])");
  const Scene s = parse_scene(j, "s.json");
  ASSERT_EQ(s.boundary_surfaces.size(), 2u);
  EXPECT_EQ(s.boundary_surfaces[1], SurfaceBoundary::beta_end);
  EXPECT_EQ(s.volumetric_boundaries.size(), 4u);
  EXPECT_TRUE(s.priority_sort && s.reference && s.maximum_intensity);
}

TEST(Scene, RoundTripsThroughJson) {
  json j = minimal();
  j["camera"] = json::parse(R"({"projection": "perspective", "view_direction": [1, 2, 3]})");
  j["steps"] = {1, 3};
  j["transfer"] = json::parse(R"({"tau": 0.5, "colours": [[0,0,1],[0,1,0],[1,0,0]]})");
  const Scene a = parse_scene(j, "s.json");
  const Scene b = parse_scene(scene_to_json(a), "again");
  EXPECT_EQ(scene_to_json(a), scene_to_json(b));
  EXPECT_EQ(b.camera.projection, Projection::perspective);
  EXPECT_EQ(b.colours.size(), 3u);
  EXPECT_EQ(b.tau, 0.5);
}

// Each case: a JSON patch (merged into the minimal scene) and the path the error must name.
struct BadCase {
  const char* patch;
  const char* where;
};

class BadScene : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScene, IsAnInputErrorNamingThePath) {
  json j = minimal();
  const json patch = json::parse(GetParam().patch);
  for (const auto& [k, v] : patch.items()) {
    if (v.is_null()) j.erase(k);
    else j[k] = v;
  }
  try {
    parse_scene(j, "bad.json");
    FAIL() << "accepted " << j.dump();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.json");
    EXPECT_EQ(e.where(), GetParam().where) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadScene,
    ::testing::Values(
        BadCase{R"({"colour": 1})", "colour"},
        BadCase{R"({"data": null})", "data"},
        BadCase{R"({"data": 5})", "data"},
        BadCase{R"({"interval": [3, 1]})", "interval"},
        BadCase{R"({"interval": [1, "x"]})", "interval[1]"},
        BadCase{R"({"interval": [1]})", "interval"},
        BadCase{R"({"steps": [2, 2]})", "steps"},
        BadCase{R"({"steps": [0, 2]})", "steps[0]"},
        BadCase{R"({"camera": {"projection": "fisheye"}})", "camera.projection"},
        BadCase{R"({"camera": {"zoom": 2}})", "camera.zoom"},
        BadCase{R"({"camera": {"view_direction": [0, 0, 0]}})", "camera.view_direction"},
        BadCase{R"({"camera": {"eye": [0, 0, 5]}})", "camera.target"},
        BadCase{R"({"image": {"width": 0}})", "image.width"},
        BadCase{R"({"image": {"bits": 12}})", "image.bits"},
        BadCase{R"({"image": {"legend": 1}})", "image.legend"},
        BadCase{R"({"image": {"legend": true}, "effects": ["boundary_surfaces"]})", "image.legend"},
        BadCase{R"({"transfer": {"tau": -1}})", "transfer.tau"},
        BadCase{R"({"transfer": {"colours": [[2, 0, 0], [0, 1, 0]]}})", "transfer.colours[0][0]"},
        BadCase{R"({"transfer": {"colours": [[1, 0, 0]]}})", "transfer.colours"},
        BadCase{R"({"transfer": {"boundary_colours": {"volume_middle": [1, 1, 1]}}})",
                "transfer.boundary_colours.volume_middle"},
        BadCase{R"({"variant": "fast"})", "variant"},
        BadCase{R"({"camera": {"frame": "tight"}})", "camera.frame"},
        BadCase{R"({"classification": "gpu"})", "classification"},
        BadCase{R"({"projection_direction": [0, 0, 0, 0]})", "projection_direction"},
        BadCase{R"({"effects": []})", "effects"},
        BadCase{R"({"effects": ["volume", "glow"]})", "effects[1]"},
        BadCase{R"({"effects": ["volume", "volume"]})", "effects[1]"},
        BadCase{R"({"effects": [{"boundary_surfaces": ["alpha_middle"]}]})",
                "effects[0].boundary_surfaces[0]"},
        BadCase{R"({"effects": [{"volumetric_boundaries": []}]})", "effects[0].volumetric_boundaries"},
        BadCase{R"({"effects": ["priority_sort", "volume"]})", "effects"},
        BadCase{R"({"effects": [{"reference": [1]}, "volume"]})", "effects[0].reference"}));

TEST(Scene, FileErrorsNameTheFile) {
  tviv::test::TempDir dir;
  EXPECT_THROW(read_scene_file(dir / "missing.json"), InputError);
  tviv::test::write_text(dir / "broken.json", "{\"data\": ");
  try {
    read_scene_file(dir / "broken.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos);
  }
}

TEST(Scene, RelativeDataPathsAreRelativeToTheSceneFile) {
  tviv::test::TempDir dir;
  tviv::test::write_text(dir / "s.json",
                         R"({"data": ["a.vti", "synthetic:ramp", "/abs/b.vti"], "interval": [0, 1],
                             "effects": ["volume"]})");
  const Scene s = read_scene_file(dir / "s.json");
  EXPECT_EQ(s.data[0], (dir.path() / "a.vti").string());
  EXPECT_EQ(s.data[1], "synthetic:ramp");
  EXPECT_EQ(s.data[2], "/abs/b.vti");
}

// The scene inputs the fuzzer found crashes with (tests/data/regressions/scene/), replayed
// through fuzz_scene's harness: each must be one InputError naming the file.
// number-overflow.json: a width of 1e999 escaped read_scene_file as json::out_of_range.
TEST(Scene, EveryCommittedFuzzRegressionIsACleanInputError) {
  const char* src = std::getenv("TVIV_SOURCE_DIR");
  const std::filesystem::path dir =
      std::filesystem::path(src ? src : ".") / "tests" / "data" / "regressions" / "scene";
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
  std::set<std::string> replayed;
  for (const auto& input : std::filesystem::directory_iterator(dir)) {
    SCOPED_TRACE(input.path().string());
    try {
      fuzz::feed_scene(tviv::test::read_text(input.path()));
      ADD_FAILURE() << "accepted; a committed crash input is malformed and must be rejected";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("input.json"), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << typeid(e).name() << ": " << e.what();
    }
    replayed.insert(input.path().filename().string());
  }
  EXPECT_EQ(replayed, std::set<std::string>{"number-overflow.json"});
}

}  // namespace
}  // namespace tviv::render
