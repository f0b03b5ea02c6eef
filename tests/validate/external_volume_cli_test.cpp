// `tviv validate --volume FILE` end to end: a correct volume passes (exit 0); one simplex or
// tetrahedron dropped, duplicated or flipped, or a vertex moved, fails (exit 1) naming it; bad
// volume files are one error line with exit 2.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "hand_vtu.hpp"
#include "test_support.hpp"
#include "tviv/core/io.hpp"
#include "tviv/geometry/extract_io.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;
using test::run_tviv;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// Sum of det / 24 over the simplices, written out here rather than taken from tviv.
double total_volume4_of(const SimplexMesh4& m) {
  double total = 0;
  for (const auto& s : m.simplices) {
    double a[4][4];
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 4; ++c) a[i][c] = m.points[s[i + 1]][c] - m.points[s[0]][c];
    double det = 1;  // Gaussian elimination with partial pivoting
    for (int col = 0; col < 4; ++col) {
      int p = col;
      for (int r = col + 1; r < 4; ++r)
        if (std::abs(a[r][col]) > std::abs(a[p][col])) p = r;
      if (a[p][col] == 0) {
        det = 0;
        break;
      }
      if (p != col) {
        for (int c = 0; c < 4; ++c) std::swap(a[p][c], a[col][c]);
        det = -det;
      }
      det *= a[col][col];
      for (int r = col + 1; r < 4; ++r) {
        const double f = a[r][col] / a[col][col];
        for (int c = col; c < 4; ++c) a[r][c] -= f * a[col][c];
      }
    }
    total += det / 24;
  }
  return total;
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

constexpr const char* kLinear = "--data linear --alpha 0.8 --beta 1.6";

// A .tv4 of the synthetic linear field, made by `tviv extract`.
fs::path linear_tv4(const test::TempDir& dir) {
  const fs::path out = dir / "v.tv4";
  const auto r = run_tviv(std::string("extract ") + kLinear + " --no-validate --quiet -o " + q(out));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return out;
}

TEST(ExternalVolumeCli, ATv4PassesWithTheClosedFormAndTheReextraction) {
  test::TempDir dir;
  const auto r = run_tviv("validate --volume " + q(linear_tv4(dir)) + " " + kLinear);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const char* line : {"pass  facets", "pass  orientations", "pass  values", "pass  positions",
                           "pass  volume:", "pass  volume_vs_extraction", "PASS: ",
                           "note  checked pair by pair (1 step pairs"})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  const auto j = run_tviv("validate --json --volume " + q(dir / "v.tv4") + " " + kLinear);
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto report = nlohmann::json::parse(j.out);
  EXPECT_TRUE(report["validation"]["passed"].get<bool>());
  EXPECT_EQ(report["volume"].get<std::string>(), (dir / "v.tv4").string());
}

TEST(ExternalVolumeCli, ABrokenTv4FailsNamingTheOffender) {
  test::TempDir dir;
  const SimplexMesh4 good = read_simplex_mesh(linear_tv4(dir));
  ASSERT_GT(good.simplices.size(), 10u);
  struct Case {
    const char* name;
    SimplexMesh4 mesh;
    std::string expect;
  };
  std::vector<Case> cases;
  {
    SimplexMesh4 m = good;
    m.simplices.erase(m.simplices.begin() + 5);
    m.simplex_cell.erase(m.simplex_cell.begin() + 5);
    cases.push_back({"dropped", m, "a crack"});
  }
  {
    SimplexMesh4 m = good;
    m.simplices.push_back(m.simplices[0]);  // its facets' other users come later
    m.simplex_cell.push_back(m.simplex_cell[0]);
    cases.push_back({"duplicated", m, "used by 3 simplices"});
  }
  {
    SimplexMesh4 m = good;
    std::swap(m.simplices[0][0], m.simplices[0][1]);
    cases.push_back({"flipped", m, "of simplex 0 ("});
  }
  {
    SimplexMesh4 m = good;
    m.points[7][2] += 1e-6;
    cases.push_back({"moved", m, "vertex 7 ("});
  }
  for (const Case& c : cases) {
    const fs::path file = dir / (std::string(c.name) + ".tv4");
    write_simplex_mesh(file, c.mesh);
    const auto r = run_tviv("validate --volume " + q(file) + " " + kLinear);
    EXPECT_EQ(r.exit_code, 1) << c.name << "\n" << r.out << r.err;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.name << "\n" << r.out;
    EXPECT_NE(r.out.find("FAIL: "), std::string::npos) << r.out;
    if (std::string(c.name) == "duplicated") EXPECT_NE(r.out.find("of simplex 0 ("), std::string::npos) << r.out;
  }
}

// Simplices in another order than tviv writes (reversed): the file is read whole, says so, and
// passes the same checks.
TEST(ExternalVolumeCli, ATv4NotInPairOrderIsReadWholeAndPasses) {
  test::TempDir dir;
  const std::string three = "--data blobs --synth-dims 12 12 12 --synth-steps 3 --alpha 20 --beta 40";
  const auto x = run_tviv("extract " + three + " --no-validate --quiet -o " + q(dir / "v.tv4"));
  ASSERT_EQ(x.exit_code, 0) << x.err;
  SimplexMesh4 m = read_simplex_mesh(dir / "v.tv4");
  std::reverse(m.simplices.begin(), m.simplices.end());
  std::reverse(m.simplex_cell.begin(), m.simplex_cell.end());
  write_simplex_mesh(dir / "reversed.tv4", m);
  const auto r = run_tviv("validate --volume " + q(dir / "reversed.tv4") + " " + three);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("note  read whole: not in pair order (simplex "), std::string::npos) << r.out;
  const auto ok = run_tviv("validate --volume " + q(dir / "v.tv4") + " " + three);
  EXPECT_EQ(ok.exit_code, 0) << ok.out << ok.err;
  EXPECT_NE(ok.out.find("note  checked pair by pair (2 step pairs"), std::string::npos) << ok.out;
}

TEST(ExternalVolumeCli, AVersion1Tv4IsStillRead) {
  test::TempDir dir;
  std::string bytes = test::read_text(linear_tv4(dir));
  // Rewrite as version 1: version field 1, no origin (version 3's, 0 here, after the counts),
  // checksum from version 1's basis over the same bytes.
  ASSERT_EQ(bytes.substr(32, 24), std::string(24, '\0'));
  bytes.erase(32, 24);
  const std::uint32_t one = 1;
  std::memcpy(bytes.data() + 8, &one, 4);
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i + 8 < bytes.size(); ++i)
    h = (h ^ static_cast<unsigned char>(bytes[i])) * 1099511628211ull;
  std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
  test::write_text(dir / "v1.tv4", bytes);
  const auto r = run_tviv("validate --volume " + q(dir / "v1.tv4") + " " + kLinear);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto info = run_tviv("info --json " + q(dir / "v1.tv4"));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["version"].get<int>(), 1) << info.out;
}

TEST(ExternalVolumeCli, BadTv4FilesAreOneLineExit2) {
  test::TempDir dir;
  const std::string bytes = test::read_text(linear_tv4(dir));
  std::string corrupt = bytes;
  corrupt[bytes.size() - 1] ^= 1;
  test::write_text(dir / "checksum.tv4", corrupt);
  test::write_text(dir / "short.tv4", bytes.substr(0, bytes.size() / 2));
  // The data does not fit: the linear volume against a two-step 4 x 3 x 2 series.
  Dataset small;
  small.grid = RegularGrid{{4, 3, 2}, {0, 0, 0}, {1, 1, 1}};
  small.point_arrays = {DataArray{"f", 1, std::vector<double>(24, 1.0)}};
  write_dataset(dir / "small.vti", small);
  const std::string other = "--data " + q(dir / "small.vti") + " " + q(dir / "small.vti") +
                            " --times 0 1 --alpha 0.8 --beta 1.6";
  for (const auto& [file, args] : std::vector<std::pair<std::string, std::string>>{
           {"checksum.tv4", kLinear}, {"short.tv4", kLinear}, {"none.tv4", kLinear},
           {"v.tv4", other}}) {
    const auto r = run_tviv("validate --volume " + q(dir / file) + " " + args);
    EXPECT_EQ(r.exit_code, 2) << file << "\n" << r.out << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  }
  EXPECT_NE(run_tviv("info " + q(dir / "checksum.tv4")).err.find("checksum"), std::string::npos);
}

TEST(ExternalVolumeCli, InfoDescribesATv4) {
  test::TempDir dir;
  const fs::path file = linear_tv4(dir);
  const SimplexMesh4 m = read_simplex_mesh(file);
  const auto r = run_tviv("info --json " + q(file));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["simplices"].get<std::size_t>(), m.simplices.size());
  EXPECT_EQ(j["points"].get<std::size_t>(), m.points.size());
  EXPECT_EQ(j["version"].get<int>(), 3);
  EXPECT_TRUE(j["checksum_ok"].get<bool>());
  EXPECT_EQ(j["alpha"].get<double>(), 0.8);  // the interval of kLinear, carried by the crossings
  EXPECT_EQ(j["beta"].get<double>(), 1.6);
  EXPECT_EQ(j["bounds"][0][3].get<double>(), 0.0);
  // Two determinant formulas: equal to rounding (85,400 terms of ~1e-16 relative error each).
  EXPECT_NEAR(j["total_4_volume"].get<double>(), total_volume4_of(m), 1e-12);
  const auto text = run_tviv("info " + q(file));
  EXPECT_NE(text.out.find("version 3"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find(std::to_string(m.simplices.size()) + " 4-simplices"), std::string::npos)
      << text.out;
}

// ---- 3D: a hand-written .vtu (another program's file) against a .vti of f = x

struct SlabFiles {
  test::TempDir dir;
  std::string data;
  SlabFiles() {
    Dataset d;
    d.grid = test::slab_grid();
    d.point_arrays = {DataArray{"f", 1, test::slab_values()}};
    write_dataset(dir / "slab.vti", d);
    data = "--data " + q(dir / "slab.vti") + " --alpha 0.5 --beta 1.5";
  }
  test::CommandResult check(const std::string& name, const test::HandMesh& m, int type = 10) {
    test::write_text(dir / name, test::vtu_text(m, type));
    return run_tviv("validate --volume " + q(dir / name) + " " + data);
  }
};

TEST(ExternalVolumeCli, AHandWrittenVtuPassesAndBrokenOnesFailNamingTheTetrahedron) {
  SlabFiles f;
  const auto ok = f.check("ok.vtu", test::slab_mesh());
  EXPECT_EQ(ok.exit_code, 0) << ok.out << ok.err;
  EXPECT_NE(ok.out.find("pass  volume_vs_extraction"), std::string::npos) << ok.out;
  // The same as a legacy .vtk, and with one tetrahedron flipped there.
  test::write_text(f.dir / "ok.vtk", test::vtk_legacy_text(test::slab_mesh()));
  const auto legacy = run_tviv("validate --volume " + q(f.dir / "ok.vtk") + " " + f.data);
  EXPECT_EQ(legacy.exit_code, 0) << legacy.out << legacy.err;
  test::HandMesh flipped = test::slab_mesh();
  std::swap(flipped.tets[8][0], flipped.tets[8][3]);
  test::write_text(f.dir / "flipped.vtk", test::vtk_legacy_text(flipped));
  const auto bad = run_tviv("validate --volume " + q(f.dir / "flipped.vtk") + " " + f.data);
  EXPECT_EQ(bad.exit_code, 1) << bad.out << bad.err;
  EXPECT_NE(bad.out.find("inverted tetrahedron 8 "), std::string::npos) << bad.out;
  struct Case {
    const char* name;
    test::HandMesh mesh;
    std::string expect;
  };
  std::vector<Case> cases;
  test::HandMesh m = test::slab_mesh();
  m.tets.erase(m.tets.begin() + 4);
  cases.push_back({"dropped.vtu", m, "a crack"});
  m = test::slab_mesh();
  m.tets.push_back(m.tets[7]);
  cases.push_back({"duplicated.vtu", m, "of tetrahedron 7 "});
  m = test::slab_mesh();
  std::swap(m.tets[3][1], m.tets[3][2]);
  cases.push_back({"flipped.vtu", m, "inverted tetrahedron 3 "});
  m = test::slab_mesh();
  m.points[11][0] = 1.75;  // (1.5, 1, 1) pushed beyond beta
  cases.push_back({"moved.vtu", m, "(1.75, 1, 1)"});
  for (const Case& c : cases) {
    const auto r = f.check(c.name, c.mesh);
    EXPECT_EQ(r.exit_code, 1) << c.name << "\n" << r.out << r.err;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.name << "\n" << r.out;
  }
}

TEST(ExternalVolumeCli, BadVtuInputsAreOneLineExit2) {
  SlabFiles f;
  const std::string io = std::string(TVIV_TEST_SOURCE_DIR) + "/tests/data/io/";
  test::HandMesh outside = test::slab_mesh();
  outside.points[3][1] = -0.25;  // below the grid's y = 0
  test::write_text(f.dir / "outside.vtu", test::vtu_text(outside));
  const std::string text = test::vtu_text(test::slab_mesh());
  test::write_text(f.dir / "truncated.vtu", text.substr(0, text.size() / 2));
  // Files VTK wrote: hexahedra; wedges and pyramids.
  for (const std::string& file :
       {(f.dir / "outside.vtu").string(), (f.dir / "truncated.vtu").string(),
        (f.dir / "none.vtu").string(), io + "vtu_hexahedron.vtu", io + "vtu_wedge_pyramid.vtu"}) {
    const auto r = run_tviv("validate --volume " + q(file) + " " + f.data);
    EXPECT_EQ(r.exit_code, 2) << file << "\n" << r.out << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(fs::path(file).filename().string()), std::string::npos) << r.err;
  }
  // A 3D volume needs one step of data.
  const auto two = run_tviv("validate --volume " + q(f.dir / "outside.vtu") + " --data " +
                            q(f.dir / "slab.vti") + " " + q(f.dir / "slab.vti") +
                            " --times 0 1 --alpha 0.5 --beta 1.5");
  EXPECT_EQ(two.exit_code, 2) << two.err;
  EXPECT_NE(two.err.find("--steps"), std::string::npos) << two.err;
}

// tviv's own 3D interval volume at t1 (`extract --boundaries`), as a file, against step 1.
TEST(ExternalVolumeCli, TvivsVolumeAtT1PassesAgainstStep1) {
  test::TempDir dir;
  const auto x = run_tviv("extract --data blobs --synth-steps 2 --alpha 20 --beta 40 --boundaries "
                          "--no-validate --quiet -o " + q(dir / "b.tv4"));
  ASSERT_EQ(x.exit_code, 0) << x.err;
  const auto r = run_tviv("validate --volume " + q(dir / "b_volume_t1.vtu") +
                          " --data blobs --synth-steps 2 --steps 1 --alpha 20 --beta 40");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

// Real data: viscous fingers steps 1-2, [20, 40]. The .tv4 passes; its volume at t1 (a
// tetrahedral .vtu) passes with 29 tetrahedra inverted by interpolation (positive at the cell
// table's vertex positions), and fails once one tetrahedron is flipped.
TEST(ExternalVolumeCli, ViscousFingersVolumesPassAndAFlippedTetrahedronFails) {
  TVIV_REQUIRE_DATA("viscous-fingers/002_density_002_064_2.0.vti");
  const std::string d = test::data_file("viscous-fingers").string();
  const std::string data = "--data " + q(d + "/001_density_001_064_2.0.vti") + " " +
                           q(d + "/002_density_002_064_2.0.vti") + " --alpha 20 --beta 40";
  test::TempDir dir;
  const auto x = run_tviv("extract " + data + " --boundaries --no-validate --quiet -o " + q(dir / "vf.tv4"));
  ASSERT_EQ(x.exit_code, 0) << x.err;
  const auto v4 = run_tviv("validate --volume " + q(dir / "vf.tv4") + " " + data);
  EXPECT_EQ(v4.exit_code, 0) << v4.out << v4.err;
  const auto v3 = run_tviv("validate --volume " + q(dir / "vf_volume_t1.vtu") + " --steps 1 " + data);
  EXPECT_EQ(v3.exit_code, 0) << v3.out << v3.err;
  EXPECT_EQ(v3.out.find(" 0 inverted by interpolation"), std::string::npos) << v3.out;
  EXPECT_NE(v3.out.find("inverted by interpolation only"), std::string::npos) << v3.out;
  const Dataset t1 = read_dataset((dir / "vf_volume_t1.vtu").string());
  const auto& g = std::get<TetrahedralGrid>(t1.grid);
  TetMesh3 flipped;
  flipped.points = g.points;
  for (const auto& t : g.tets)
    flipped.tets.push_back({static_cast<std::uint32_t>(t[0]), static_cast<std::uint32_t>(t[1]),
                            static_cast<std::uint32_t>(t[2]), static_cast<std::uint32_t>(t[3])});
  std::swap(flipped.tets[1000][0], flipped.tets[1000][1]);
  write_vtu(dir / "flipped.vtu", flipped);
  const auto bad = run_tviv("validate --volume " + q(dir / "flipped.vtu") + " --steps 1 " + data);
  EXPECT_EQ(bad.exit_code, 1) << bad.out << bad.err;
  EXPECT_NE(bad.out.find("inverted tetrahedron 1000 "), std::string::npos) << bad.out;
}

// Volumes VTK's filters wrote (tests/data/volumes/README.md), on tetrahedral and curvilinear data.
TEST(ExternalVolumeCli, VtkMadeVolumesOnTetrahedralAndCurvilinearData) {
  const std::string v = std::string(TVIV_TEST_SOURCE_DIR) + "/tests/data/volumes/";
  const std::string interval = " --array f --alpha 0.55 --beta 1.25";
  const auto tets = run_tviv("validate --volume " + q(v + "vtk_tets_linear.vtu") + " --data " +
                             q(v + "vtk_tets_data.vtu") + interval);
  EXPECT_EQ(tets.exit_code, 0) << tets.out << tets.err;
  // Another cell table on sheared hexahedra: accepted only with a stated relative tolerance.
  const auto curvi = run_tviv("validate --volume " + q(v + "vtk_curvilinear_linear.vtu") + " --data " +
                              q(v + "vtk_curvilinear_data.vts") + interval + " --volume-tolerance 1e-3");
  EXPECT_EQ(curvi.exit_code, 0) << curvi.out << curvi.err;
  const auto dropped = run_tviv("validate --volume " + q(v + "vtk_regular_linear_dropped.vtu") +
                                " --data " + q(v + "vtk_regular_data.vti") + interval);
  EXPECT_EQ(dropped.exit_code, 1) << dropped.out << dropped.err;
  EXPECT_NE(dropped.out.find("a crack"), std::string::npos) << dropped.out;
}

}  // namespace
}  // namespace tviv
