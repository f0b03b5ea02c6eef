// Checks of volumes tviv did not make (validate/external_volume.hpp): a correct volume passes,
// and a simplex or tetrahedron dropped, duplicated or flipped, or a vertex moved, fails with the
// offender named. The 3D volumes include one written here by hand in VTK's XML format (not by
// tviv's writers), read back with tviv's reader, as a file from another program would be.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "test_support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/extract_io.hpp"
#include "tviv/geometry/polytope.hpp"
#include "tviv/validate/external_volume.hpp"
#include "hand_vtu.hpp"
#include "volume_fixtures.hpp"

namespace tviv {
namespace {

// A field curved in space and time (so that crossings fall between nodes everywhere).
double wave(const Vec3& p, double t) {
  return std::sin(3 * p[0] + t) + std::cos(2 * p[1] - t) + 0.5 * p[2];
}

struct Volume4 {
  TimeSeries series;
  SimplexMesh4 mesh;
  double alpha = 0.2, beta = 1.1;
};

const Volume4& volume4() {
  static const Volume4 v = [] {
    Volume4 out;
    out.series = test::series_of(test::box(6), {0.0, 0.5, 1.0}, wave);
    ExtractTables tables;
    tables.cube4 = &test::cube4_table();
    ExtractOptions o;
    o.alpha = out.alpha;
    o.beta = out.beta;
    out.mesh = extract_interval_volume(out.series, tables, o);
    return out;
  }();
  return v;
}

ConsistencyReport check4(const SimplexMesh4& m) {
  const Volume4& v = volume4();
  return validate_external_volume4(m, v.series, v.alpha, v.beta, {"test.tv4", {}, "", true, &test::cube4_table()});
}

TEST(ExternalVolume4, TvivsOwnExtractionPassesEveryCheck) {
  const ConsistencyReport r = check4(volume4().mesh);
  ASSERT_GT(volume4().mesh.simplices.size(), 100u);
  EXPECT_TRUE(r.passed()) << r.summary();
  for (const char* name : {"facets", "orientations", "values", "positions", "volume_vs_extraction"})
    EXPECT_NE(r.find(name), nullptr) << name;
}

TEST(ExternalVolume4, ADroppedSimplexFails) {
  SimplexMesh4 m = volume4().mesh;
  const std::size_t s = m.simplices.size() / 2;
  const auto dropped = m.simplices[s];
  m.simplices.erase(m.simplices.begin() + static_cast<std::ptrdiff_t>(s));
  m.simplex_cell.erase(m.simplex_cell.begin() + static_cast<std::ptrdiff_t>(s));
  const ConsistencyReport r = check4(m);
  EXPECT_FALSE(r.passed());
  const ConsistencyCheck* f = r.find("facets");
  ASSERT_FALSE(f->passed);
  EXPECT_NE(f->worst.find("crack"), std::string::npos) << f->worst;
  // The crack is a facet of the dropped simplex: its four vertices are among the dropped five.
  int shared = 0;
  for (std::uint32_t v : dropped) shared += f->worst.find("(" + std::to_string(v) + ":") != std::string::npos ||
                                            f->worst.find(", " + std::to_string(v) + ":") != std::string::npos;
  EXPECT_EQ(shared, 4) << f->worst;
}

TEST(ExternalVolume4, ADuplicatedSimplexFailsNamingIt) {
  SimplexMesh4 m = volume4().mesh;
  const std::size_t s = 17;
  m.simplices.push_back(m.simplices[s]);
  m.simplex_cell.push_back(m.simplex_cell[s]);
  const ConsistencyReport r = check4(m);
  const ConsistencyCheck* f = r.find("facets");
  ASSERT_FALSE(f->passed);
  EXPECT_EQ(f->worst_index, static_cast<std::int64_t>(s)) << f->worst;
  EXPECT_FALSE(r.find("volume_vs_extraction")->passed) << r.summary();
}

TEST(ExternalVolume4, AFlippedSimplexFailsNamingIt) {
  SimplexMesh4 m = volume4().mesh;
  std::swap(m.simplices[0][3], m.simplices[0][4]);  // simplex 0: its neighbours come later
  const ConsistencyReport r = check4(m);
  EXPECT_FALSE(r.passed());
  const ConsistencyCheck* f = r.find("facets");
  ASSERT_FALSE(f->passed);
  EXPECT_EQ(f->worst_index, 0) << f->worst;
  EXPECT_NE(f->worst.find("same orientation"), std::string::npos) << f->worst;
}

TEST(ExternalVolume4, AMovedVertexFailsNamingIt) {
  for (bool node : {false, true}) {
    SimplexMesh4 m = volume4().mesh;
    std::size_t v = 0;
    while (m.keys[v].is_node() != node) ++v;
    m.points[v][1] = std::nextafter(m.points[v][1], 10.0);  // one unit in the last place
    // Within tolerance for a crossing (another formula's rounding); so move it further.
    m.points[v][1] += 1e-9;
    const ConsistencyReport r = check4(m);
    const ConsistencyCheck* p = r.find("positions");
    ASSERT_FALSE(p->passed) << (node ? "node" : "crossing");
    EXPECT_NE(p->worst.find("vertex " + std::to_string(v) + " "), std::string::npos) << p->worst;
    EXPECT_EQ(r.find("facets")->failures, 0u);  // topology unchanged: only positions see it
  }
}

TEST(ExternalVolume4, APositionOffByRoundingPassesCountedAndANodeMustBeExact) {
  SimplexMesh4 m = volume4().mesh;
  std::size_t v = 0;
  while (m.keys[v].is_node() || m.points[v][0] == 0) ++v;
  m.points[v][0] = std::nextafter(m.points[v][0], 10.0);
  const ConsistencyReport r = check4(m);
  EXPECT_TRUE(r.find("positions")->passed) << r.find("positions")->worst;
  EXPECT_NE(r.find("positions")->detail.find("1 within"), std::string::npos)
      << r.find("positions")->detail;
  std::size_t n = 0;
  while (!m.keys[n].is_node() || m.points[n][0] == 0) ++n;
  m.points[n][0] = std::nextafter(m.points[n][0], 10.0);
  EXPECT_FALSE(check4(m).find("positions")->passed);
}

TEST(ExternalVolume4, AWrongKeyOrValueFails) {
  SimplexMesh4 m = volume4().mesh;
  std::size_t v = 0;
  while (m.keys[v].is_node()) ++v;
  m.keys[v].level ^= 1;  // the other isovalue: the edge does not straddle it, or the value is wrong
  const ConsistencyReport r = check4(m);
  ASSERT_FALSE(r.find("values")->passed);
  EXPECT_NE(r.find("values")->worst.find("vertex " + std::to_string(v) + " "), std::string::npos);
}

// A tetrahedral grid (TetGen's box): prism cells, keys on tetrahedron edges.
TEST(ExternalVolume4, ATetrahedralGridVolumePassesAndANonEdgeKeyFails) {
  const TetrahedralGrid grid = tetgen_mesh("box", 0.01);
  const TimeSeries series = test::series_of(grid, {0.0, 1.0}, wave);
  ExtractTables tables;
  tables.prism = &test::prism_table();
  ExtractOptions o;
  o.alpha = 0.2;
  o.beta = 1.1;
  SimplexMesh4 m = extract_interval_volume(series, tables, o);
  ASSERT_GT(m.simplices.size(), 50u);
  const ExternalVolumeOptions opt{"tets.tv4", {}, "", true, &test::prism_table()};
  const ConsistencyReport r = validate_external_volume4(m, series, 0.2, 1.1, opt);
  EXPECT_TRUE(r.passed()) << r.summary();
  std::size_t v = 0;
  while (m.keys[v].is_node() || m.keys[v].a / node_count(grid) != m.keys[v].b / node_count(grid)) ++v;
  // A crossing re-keyed onto two nodes of one step that share no tetrahedron: not an edge.
  const auto N = static_cast<SpaceTimeNode>(node_count(grid));
  const auto n = static_cast<std::int64_t>(m.keys[v].a % N);
  const SpaceTimeNode step = m.keys[v].a / N;
  std::int64_t other = 0;
  auto joined = [&](std::int64_t x) {
    for (const auto& t : grid.tets)
      if (std::count(t.begin(), t.end(), n) && std::count(t.begin(), t.end(), x)) return true;
    return false;
  };
  while (other == n || joined(other)) ++other;
  m.keys[v].a = static_cast<SpaceTimeNode>(std::min(n, other)) + step * N;
  m.keys[v].b = static_cast<SpaceTimeNode>(std::max(n, other)) + step * N;
  const ConsistencyReport bad = validate_external_volume4(m, series, 0.2, 1.1, opt);
  ASSERT_FALSE(bad.find("values")->passed);
  EXPECT_NE(bad.find("values")->worst.find("not a space-time grid edge"), std::string::npos)
      << bad.find("values")->worst;
}

TEST(ExternalVolume4, KeysOutsideTheDataAreBadInput) {
  SimplexMesh4 m = volume4().mesh;
  const auto nodes = static_cast<SpaceTimeNode>(node_count(volume4().series.grid()));
  m.keys[3] = VertexKey{5 * nodes, 5 * nodes, 0};  // step 6 of a 3-step series
  try {
    check4(m);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("test.tv4"), std::string::npos) << e.what();
  }
}

// ---- 4D, streamed from the file pair by pair

// The streamed report of `m` written to a file, beside the whole-volume one: every check the same.
void expect_streamed_equals_whole(const SimplexMesh4& m, bool expect_streamed = true,
                                  bool expect_pass = true) {
  const Volume4& v = volume4();
  test::TempDir dir;
  write_simplex_mesh(dir / "v.tv4", m);
  const ExternalVolumeOptions opt{"test.tv4", {}, "", true, &test::cube4_table()};
  SimplexMeshFileReader in(dir / "v.tv4");
  const ExternalVolumeFileReport f =
      validate_external_volume4_file(in, (dir / "v.tv4").string(), v.series, v.alpha, v.beta, opt);
  EXPECT_EQ(f.streamed, expect_streamed) << f.why_not;
  EXPECT_EQ(f.report.passed(), expect_pass) << f.report.summary();
  const ConsistencyReport whole = check4(m);
  ASSERT_EQ(f.report.checks.size(), whole.checks.size()) << f.report.summary() << whole.summary();
  for (std::size_t i = 0; i < whole.checks.size(); ++i) {
    const ConsistencyCheck &a = f.report.checks[i], &b = whole.checks[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.passed, b.passed) << a.name;
    EXPECT_EQ(a.failures, b.failures) << a.name;
    EXPECT_EQ(a.checked, b.checked) << a.name;
    EXPECT_EQ(a.worst, b.worst) << a.name;
    EXPECT_EQ(a.worst_index, b.worst_index) << a.name;
    EXPECT_EQ(a.detail, b.detail) << a.name;
  }
  EXPECT_EQ(f.report.simplices, whole.simplices);
  EXPECT_EQ(f.report.vertices, whole.vertices);
}

TEST(ExternalVolume4Stream, AFileReadPairByPairGivesTheWholeVolumesReport) {
  ASSERT_GE(volume4().series.step_count(), 3u);  // two pairs: facets held across the shared step
  expect_streamed_equals_whole(volume4().mesh);
}

TEST(ExternalVolume4Stream, BrokenFilesFailPairByPairAsTheyDoWhole) {
  const SimplexMesh4& good = volume4().mesh;
  {
    SimplexMesh4 m = good;  // a simplex of the second pair dropped: a crack on the shared step or inside
    const std::size_t s = m.simplices.size() * 3 / 4;
    m.simplices.erase(m.simplices.begin() + static_cast<std::ptrdiff_t>(s));
    m.simplex_cell.erase(m.simplex_cell.begin() + static_cast<std::ptrdiff_t>(s));
    expect_streamed_equals_whole(m, true, false);
  }
  {
    SimplexMesh4 m = good;  // flipped
    std::swap(m.simplices[m.simplices.size() - 1][0], m.simplices[m.simplices.size() - 1][1]);
    expect_streamed_equals_whole(m, true, false);
  }
  {
    SimplexMesh4 m = good;  // a vertex of the second pair moved
    m.points[m.points.size() - 3][1] += 1e-6;
    expect_streamed_equals_whole(m, true, false);
  }
  {
    SimplexMesh4 m = good;  // a duplicated simplex of the first pair, placed in the first pair
    m.simplices.insert(m.simplices.begin() + 1, m.simplices[0]);
    m.simplex_cell.insert(m.simplex_cell.begin() + 1, m.simplex_cell[0]);
    expect_streamed_equals_whole(m, true, false);
  }
}

TEST(ExternalVolume4Stream, AFileNotInPairOrderIsReadWholeAndSaysWhy) {
  SimplexMesh4 m = volume4().mesh;
  std::reverse(m.simplices.begin(), m.simplices.end());
  std::reverse(m.simplex_cell.begin(), m.simplex_cell.end());
  expect_streamed_equals_whole(m, false);
}

// ---------------------------------------------------------------------------------------- 3D

using test::HandMesh;
using test::slab_grid;
using test::slab_mesh;
using test::slab_values;
using test::vtu_text;

ConsistencyReport check3(const HandMesh& m) {
  test::TempDir dir;
  test::write_text(dir / "v.vtu", vtu_text(m));
  const Dataset d = read_dataset((dir / "v.vtu").string());
  const std::vector<double> f = slab_values();
  return validate_external_volume3(std::get<TetrahedralGrid>(d.grid), slab_grid(), f, 0.5, 1.5,
                                   {"v.vtu", {}, "", true, &test::cube3_table()});
}

TEST(ExternalVolume3, AHandWrittenVtuOfTheRightVolumePasses) {
  const ConsistencyReport r = check3(slab_mesh());
  EXPECT_TRUE(r.passed()) << r.summary();
  EXPECT_NE(r.find("values")->detail.find("Float32"), std::string::npos) << r.find("values")->detail;
}

TEST(ExternalVolume3, ADroppedTetrahedronFails) {
  HandMesh m = slab_mesh();
  m.tets.erase(m.tets.begin() + 4);  // the inner tetrahedron of the first box
  const ConsistencyReport r = check3(m);
  ASSERT_FALSE(r.find("facets")->passed) << r.summary();
  EXPECT_NE(r.find("facets")->worst.find("crack"), std::string::npos);
  EXPECT_FALSE(r.find("volume_vs_extraction")->passed);
}

TEST(ExternalVolume3, ADuplicatedTetrahedronFailsNamingIt) {
  HandMesh m = slab_mesh();
  m.tets.push_back(m.tets[2]);
  const ConsistencyReport r = check3(m);
  ASSERT_FALSE(r.find("facets")->passed);
  EXPECT_EQ(r.find("facets")->worst_index, 2) << r.find("facets")->worst;
  EXPECT_NE(r.find("facets")->worst.find("tetrahedron 2 "), std::string::npos);
}

TEST(ExternalVolume3, AFlippedTetrahedronFailsNamingIt) {
  HandMesh m = slab_mesh();
  std::swap(m.tets[6][0], m.tets[6][1]);
  const ConsistencyReport r = check3(m);
  const ConsistencyCheck* o = r.find("orientations");
  ASSERT_FALSE(o->passed);
  EXPECT_EQ(o->worst_index, 6);
  EXPECT_NE(o->worst.find("inverted tetrahedron 6 [("), std::string::npos) << o->worst;
}

TEST(ExternalVolume3, AVertexMovedOffTheIsosurfaceFails) {
  HandMesh m = slab_mesh();
  m.points[0][0] = 0.625;  // (0.5, 0, 0) -> (0.625, 0, 0): faces there leave f = alpha
  const ConsistencyReport r = check3(m);
  EXPECT_FALSE(r.find("facets")->passed) << r.summary();
  EXPECT_FALSE(r.find("volume_vs_extraction")->passed);
  m = slab_mesh();
  m.points[2][0] = 1.625;  // outside [alpha, beta]
  const ConsistencyReport s = check3(m);
  ASSERT_FALSE(s.find("values")->passed);
  EXPECT_NE(s.find("values")->worst.find("(1.625, 0, 0)"), std::string::npos) << s.find("values")->worst;
}

TEST(ExternalVolume3, AVolumeOutsideTheDataIsBadInput) {
  HandMesh m = slab_mesh();
  m.points[5][2] = 2.0;  // z beyond the grid's [0, 1]
  EXPECT_THROW(check3(m), InputError);
}

// A tviv-made 3D interval volume of a curved field, through tviv's own .vtu writer (Float64).
TEST(ExternalVolume3, TvivsOwnThreeDVolumeThroughItsWriterPasses) {
  const RegularGrid g = test::box(7);
  std::vector<double> f;
  for (std::int64_t i = 0; i < node_count(g); ++i) f.push_back(wave(node_position(g, i), 0.3));
  const TetMesh3 vol = extract_interval_volume_3d(g, f, 0.2, 1.1, test::cube3_table(), 0.3);
  ASSERT_GT(vol.tets.size(), 100u);
  test::TempDir dir;
  write_vtu(dir / "iv.vtu", vol);
  const Dataset d = read_dataset((dir / "iv.vtu").string());
  const auto& tets = std::get<TetrahedralGrid>(d.grid);
  const ConsistencyReport r = validate_external_volume3(tets, g, f, 0.2, 1.1, {"iv.vtu", {}, "", true, &test::cube3_table()});
  EXPECT_TRUE(r.passed()) << r.summary();
  // And the same with one tetrahedron left out fails.
  TetrahedralGrid cut = tets;
  cut.tets.erase(cut.tets.begin() + 40);
  EXPECT_FALSE(validate_external_volume3(cut, g, f, 0.2, 1.1, {"iv.vtu", {}, "", true, &test::cube3_table()}).passed());
}

// tviv's own 3D interval volumes of a curved field on a curvilinear grid (a warped box) and on a
// tetrahedral one (TetGen's box), through tviv's writer: the located sites, boundary faces and
// values accept them, and one tetrahedron left out fails.
TEST(ExternalVolume3, TvivsOwnVolumesOnCurvilinearAndTetrahedralGridsPass) {
  CurvilinearGrid curvi;
  curvi.dims = {7, 7, 7};
  const RegularGrid box = test::box(7);
  for (std::int64_t n = 0; n < node_count(box); ++n) {
    const Vec3 p = node_position(box, n);
    curvi.points.push_back({p[0] + 0.05 * p[1] * p[2], p[1] + 0.04 * p[0], p[2] + 0.03 * p[0] * p[1]});
  }
  const std::unique_ptr<IntervalTable> simplex3 = make_interval_table(make_simplex(3));
  for (const Grid& grid : {Grid(curvi), Grid(tetgen_mesh("box", 0.01))}) {
    const bool hex = cell_kind(grid) == CellKind::Hexahedron;
    const IntervalTable& table = hex ? test::cube3_table() : *simplex3;
    std::vector<double> f;
    for (std::int64_t i = 0; i < node_count(grid); ++i) f.push_back(wave(node_position(grid, i), 0.3));
    const TetMesh3 vol = extract_interval_volume_3d(grid, f, 0.2, 1.1, table, 0.3);
    ASSERT_GT(vol.tets.size(), 50u);
    test::TempDir dir;
    write_vtu(dir / "iv.vtu", vol);
    const Dataset read = read_dataset((dir / "iv.vtu").string());
    const auto& tets = std::get<TetrahedralGrid>(read.grid);
    const ExternalVolumeOptions opt{"iv.vtu", {}, "", true, &table};
    const ConsistencyReport r = validate_external_volume3(tets, grid, f, 0.2, 1.1, opt);
    EXPECT_TRUE(r.passed()) << grid_kind_name(grid_kind(grid)) << "\n" << r.summary();
    EXPECT_EQ(r.find("facets")->detail.find("grid 0;"), std::string::npos) << r.find("facets")->detail;
    TetrahedralGrid cut = tets;
    cut.tets.erase(cut.tets.begin() + static_cast<std::ptrdiff_t>(cut.tets.size() / 2));
    const ConsistencyReport c = validate_external_volume3(cut, grid, f, 0.2, 1.1, opt);
    EXPECT_FALSE(c.find("facets")->passed) << grid_kind_name(grid_kind(grid));
    EXPECT_FALSE(c.find("volume_vs_extraction")->passed) << grid_kind_name(grid_kind(grid));
  }
}

}  // namespace
}  // namespace tviv
