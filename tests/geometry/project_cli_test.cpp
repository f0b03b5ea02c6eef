// tviv project and tviv stress from the command line: the done-when figures on real data and the
// constant plate, the Table 1 baseline failing, and bad input rejected with exit 2 and no file.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <variant>

#include "test_support.hpp"
#include "tviv/core/io.hpp"

namespace tviv::test {
namespace {

const char* kVf1 = "viscous-fingers/001_density_001_064_2.0.vti";
const char* kVf2 = "viscous-fingers/002_density_002_064_2.0.vti";

std::string vf_args() {
  return "--data '" + data_file(kVf1).string() + "' '" + data_file(kVf2).string() +
         "' --alpha 20 --beta 40";
}

nlohmann::json validator(const nlohmann::json& j, const std::string& name) {
  for (const auto& v : j["validators"])
    if (v["name"] == name) return v;
  ADD_FAILURE() << "no validator " << name;
  return {};
}

TEST(ProjectCli, ViscousFingersSteps12MeetTheDoneWhenFigures) {
  TVIV_REQUIRE_DATA(kVf1);
  TVIV_REQUIRE_DATA(kVf2);
  TempDir tmp;
  const auto out = tmp / "tets.vtu";
  const auto r = run_tviv("project " + vf_args() + " -o '" + out.string() + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double per = j["tets_per_simplex"];
  EXPECT_GE(per, 2.5);  // the paper's Table 3 has 2.69-2.78 tets per 4-simplex
  EXPECT_LE(per, 3.0);
  EXPECT_GT(j["simplices_in"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(j["tets_out"].get<std::uint64_t>(),
            static_cast<std::uint64_t>(std::llround(per * j["simplices_in"].get<double>())));
  // Projection along t of a regular grid: coincident time edges (5), collinear spatial edges
  // (4), coplanar faces (3a) and general position (1) all occur.
  for (const char* c : {"1", "3a", "4", "5"}) EXPECT_GT(j["class_histogram"][c].get<int>(), 0) << c;
  EXPECT_EQ(j["shortcut"]["differences_from_predicates"].get<int>(), 0);
  EXPECT_GT(j["shortcut"]["decided"].get<int>(), 0);
  for (const char* v : {"finite", "simplex-volume", "fibre", "constant-thickness"})
    EXPECT_TRUE(validator(j, v)["passed"].get<bool>()) << v;
  EXPECT_TRUE(j["passed"].get<bool>());
  EXPECT_GT(std::filesystem::file_size(out), 1000u);
  EXPECT_NE(read_text(out).find("Name=\"dt\""), std::string::npos);
}

TEST(ProjectCli, Table1FailsConstantThickness) {
  TVIV_REQUIRE_DATA(kVf1);
  TVIV_REQUIRE_DATA(kVf2);
  TempDir tmp;
  const auto r = run_tviv("project " + vf_args() + " -o '" + (tmp / "t1.vtu").string() +
                          "' --table1 --json --fibre-samples 200");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(validator(j, "constant-thickness")["passed"].get<bool>());
  EXPECT_FALSE(j["passed"].get<bool>());
}

TEST(ProjectCli, ConstantPlateSummedDtExactToOneInTenToTheTwelve) {
  TempDir tmp;
  const auto r = run_tviv("project --data constant-plate --alpha 0.5 --beta 1.5 -o '" +
                          (tmp / "plate.vtu").string() + "' --json --samples-per-cell 16");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto c = validator(j, "constant-thickness");
  EXPECT_TRUE(c["passed"].get<bool>());
  EXPECT_GT(c["checked"].get<int>(), 0);
  EXPECT_LE(c["max_relative_error"].get<double>(), 1e-12);
  const auto t1 = run_tviv("project --data constant-plate --alpha 0.5 --beta 1.5 -o '" +
                           (tmp / "plate1.vtu").string() + "' --json --table1");
  EXPECT_EQ(t1.exit_code, 1);
  EXPECT_FALSE(validator(nlohmann::json::parse(t1.out), "constant-thickness")["passed"].get<bool>());
}

TEST(ProjectCli, BadInputExitsTwoWithOneLineAndNoFile) {
  TempDir tmp;
  const auto out = tmp / "x.vtu";
  const std::string base = "project --data constant-plate -o '" + out.string() + "' ";
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases{
      {"--alpha 0.5 --beta 1.5 --direction 0,0,0,0", "--direction"},
      {"--alpha 0.5 --beta 1.5 --direction 0,nan,0,1", "--direction"},
      {"--alpha 0.5 --beta 1.5 --direction 1,2,3", "direction"},
      {"--alpha 2 --beta 1", "alpha"},
      {"--alpha nan --beta 1", "alpha"},
  };
  for (const auto& c : cases) {
    const auto r = run_tviv(base + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
  const auto missing = run_tviv("project --data '" + (tmp / "none.vti").string() +
                                "' --alpha 0 --beta 1 -o '" + out.string() + "'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("none.vti"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// Issue 14: `project -o X.pvd` streams one .vtu per step pair. The pieces, concatenated, are the
// one-file .vtu's tetrahedra (same points, t, dt, classes and source simplices, in order), and
// the report (counts, class histogram, verdicts) is the same; 5 steps of blobs give 4 pieces.
TEST(ProjectCli, StreamedPiecesConcatenateToTheOneFileProjection) {
  TempDir tmp;
  const std::string args =
      "project --data synthetic:blobs --synth-dims 14 14 14 --synth-steps 5 --alpha 20 --beta 40 "
      "--json --quiet -o '";
  const auto one = run_tviv(args + (tmp / "one.vtu").string() + "'");
  const auto streamed = run_tviv(args + (tmp / "many.pvd").string() + "'");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(streamed.exit_code, 0) << streamed.err;
  const auto a = nlohmann::json::parse(one.out), b = nlohmann::json::parse(streamed.out);
  EXPECT_EQ(b["pieces"], 4);
  for (const char* key : {"simplices_in", "tets_out", "class_histogram", "shortcut", "passed"})
    EXPECT_EQ(a[key], b[key]) << key;
  ASSERT_EQ(a["validators"].size(), b["validators"].size());
  for (std::size_t i = 0; i < a["validators"].size(); ++i) {
    EXPECT_EQ(a["validators"][i]["name"], b["validators"][i]["name"]);
    EXPECT_EQ(a["validators"][i]["passed"], b["validators"][i]["passed"]);
    EXPECT_EQ(a["validators"][i]["checked"], b["validators"][i]["checked"]);
  }
  const Dataset whole = read_dataset((tmp / "one.vtu").string());
  const auto& tg = std::get<TetrahedralGrid>(whole.grid);
  std::size_t tet = 0;
  for (int k = 0; k < 4; ++k) {
    const Dataset part = read_dataset((tmp / ("many/piece_0000" + std::to_string(k) + ".vtu")).string());
    const auto& pg = std::get<TetrahedralGrid>(part.grid);
    ASSERT_GT(pg.tets.size(), 0u);
    for (std::size_t i = 0; i < pg.tets.size(); ++i, ++tet) {
      ASSERT_LT(tet, tg.tets.size());
      EXPECT_EQ(part.cell_arrays[0].values[i], whole.cell_arrays[0].values[tet]);  // class
      EXPECT_EQ(part.cell_arrays[1].values[i], whole.cell_arrays[1].values[tet]);  // source
      for (int v = 0; v < 4; ++v) {
        const auto pv = std::size_t(pg.tets[i][v]), wv = std::size_t(tg.tets[tet][v]);
        EXPECT_EQ(pg.points[pv], tg.points[wv]);
        EXPECT_EQ(part.point_arrays[0].values[pv], whole.point_arrays[0].values[wv]);  // t
        EXPECT_EQ(part.point_arrays[1].values[pv], whole.point_arrays[1].values[wv]);  // dt
      }
    }
  }
  EXPECT_EQ(tet, tg.tets.size());
}

// A step that cannot be read in the middle of a streamed projection: exit 2 naming it, and no
// .pvd, no pieces and no temporary folder left.
TEST(ProjectCli, ABadStepMidStreamLeavesNoPieces) {
  TempDir tmp;
  const auto good = tmp / "good.vti", bad = tmp / "bad.vti";
  {
    Dataset d;
    RegularGrid g;
    g.dims = {10, 10, 10};
    d.grid = g;
    DataArray f{"f", 1, {}};
    for (std::int64_t i = 0; i < 1000; ++i) f.values.push_back(double(i % 10) + 0.01 * double(i / 100));
    d.point_arrays.push_back(f);
    write_dataset(good, d);
  }
  const std::string text = read_text(good);
  write_text(bad, text.substr(0, text.size() - text.size() / 3));  // appended data cut short
  TempDir out;
  const auto r = run_tviv("project --data '" + good.string() + "' '" + good.string() + "' '" +
                          bad.string() + "' --times 0 1 2 --alpha 3 --beta 6 --quiet -o '" +
                          (out / "x.pvd").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("bad.vti"), std::string::npos) << r.err;
  std::size_t left = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(out.path())) ++left;
  EXPECT_EQ(left, 0u);
}

TEST(StressCli, FamiliesPassAndUnknownFamilyIsBadInput) {
  const auto r = run_tviv("stress --family plate-offset --json --no-exact");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["passed"].get<bool>());
  EXPECT_GE(j["families"].size(), 2u);  // the built-in one and the extraction one
  for (const auto& f : j["families"]) {
    EXPECT_EQ(f["shortcut_differences"].get<int>(), 0);
    EXPECT_TRUE(f["passed"].get<bool>()) << f["family"];
  }
  const auto bad = run_tviv("stress --family no-such-family");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(count_lines(bad.err), 1) << bad.err;
}

}  // namespace
}  // namespace tviv::test
