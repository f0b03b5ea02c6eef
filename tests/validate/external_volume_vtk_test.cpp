// The 3D checks of validate/external_volume.hpp on interval volumes VTK's own filters wrote
// (tests/data/volumes, made by make_volumes.py there with python3-vtk9; these tests read the
// committed files and need no VTK): the correct ones pass on regular, curvilinear and
// tetrahedral data grids, and the ones broken with VTK's API, or here, fail naming the offender.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "test_support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"
#include "tviv/validate/external_volume.hpp"
#include "volume_fixtures.hpp"

namespace tviv {
namespace {

const std::string kDir = std::string(TVIV_TEST_SOURCE_DIR) + "/tests/data/volumes/";
constexpr double kAlpha = 0.55, kBeta = 1.25;  // make_volumes.py's linear field's interval

struct Data {
  Grid grid;
  std::vector<double> f;
};

Data data(const std::string& file, const std::string& array) {
  Dataset d = read_dataset(kDir + file);
  for (const DataArray& a : d.point_arrays)
    if (a.name == array) return {d.grid, a.values};
  ADD_FAILURE() << file << " has no array " << array;
  return {};
}

TetrahedralGrid volume(const std::string& file) {
  return std::get<TetrahedralGrid>(read_dataset(kDir + file).grid);
}

ConsistencyReport check(const TetrahedralGrid& v, const Data& d, double alpha = kAlpha,
                        double beta = kBeta, double relative = 0.0) {
  ExternalVolumeOptions o;
  o.source = "vtk.vtu";
  o.volume_relative_tolerance = relative;
  if (cell_kind(d.grid) == CellKind::Hexahedron) o.table = &test::cube3_table();  // made once
  return validate_external_volume3(v, d.grid, d.f, alpha, beta, o);
}

// det / 6, written out here.
double tet_volume(const TetrahedralGrid& v, std::size_t t) {
  const auto& p = v.points;
  const auto& c = v.tets[t];
  double e[3][3];
  for (int i = 0; i < 3; ++i)
    for (int a = 0; a < 3; ++a) e[i][a] = p[c[i + 1]][a] - p[c[0]][a];
  return (e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
          e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
          e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0])) / 6.0;
}

double total_of(const ConsistencyReport& r) {
  const ConsistencyCheck* c = r.find("volume_vs_extraction");
  return c->worst_value;  // total - reference
}

// ---- regular grid

TEST(ExternalVolumeVtk, ClipClipTetrahedralizeOnARegularGridPasses) {
  const Data d = data("vtk_regular_data.vti", "f");
  const TetrahedralGrid v = volume("vtk_regular_linear.vtu");
  const ConsistencyReport r = check(v, d);
  EXPECT_TRUE(r.passed()) << r.summary();
  // VTK writes a crossing at a node with f exactly alpha or beta (0.25 + 0.4 * 0.75 == 0.55 in
  // doubles) as a point of its own: fewer vertices after merging than points, and tetrahedra
  // that collapse.
  EXPECT_LT(r.vertices, v.points.size());
  EXPECT_EQ(r.find("facets")->detail.find(" 0 collapsed"), std::string::npos) << r.find("facets")->detail;
  EXPECT_NE(r.find("values")->detail.find("Float32"), std::string::npos) << r.find("values")->detail;
}

TEST(ExternalVolumeVtk, TheLegacyAsciiFileOfTheSameVolumePassesAtItsSixDigits) {
  const Data d = data("vtk_regular_data.vti", "f");
  const TetrahedralGrid v = volume("vtk_regular_linear.vtk");
  const ConsistencyReport r = check(v, d);
  EXPECT_TRUE(r.passed()) << r.summary();
  EXPECT_NE(r.find("values")->detail.find("decimal, 6 significant digits"), std::string::npos)
      << r.find("values")->detail;
  // The same tetrahedra as the .vtu, so the same volume to 6 digits.
  EXPECT_NEAR(total_of(r), total_of(check(volume("vtk_regular_linear.vtu"), d)), 1e-6);
}

TEST(ExternalVolumeVtk, ACurvedFieldsVolumePasses) {
  const ConsistencyReport r = check(volume("vtk_regular_curved.vtu"), data("vtk_regular_data.vti", "g"), 0.3, 0.8);
  EXPECT_TRUE(r.passed()) << r.summary();
}

TEST(ExternalVolumeVtk, ACellRemovedByVtkExtractCellsFails) {
  const Data d = data("vtk_regular_data.vti", "f");
  const TetrahedralGrid good = volume("vtk_regular_linear.vtu");
  const ConsistencyReport r = check(volume("vtk_regular_linear_dropped.vtu"), d);
  ASSERT_FALSE(r.find("facets")->passed) << r.summary();
  EXPECT_NE(r.find("facets")->worst.find("a crack"), std::string::npos) << r.find("facets")->worst;
  // Short by exactly the removed cell 7's volume.
  ASSERT_FALSE(r.find("volume_vs_extraction")->passed);
  EXPECT_NEAR(total_of(r) - total_of(check(good, d)), -tet_volume(good, 7), 1e-12);
}

TEST(ExternalVolumeVtk, ACellFlippedThroughVtkCellArrayFailsNamingIt) {
  const Data d = data("vtk_regular_data.vti", "f");
  const TetrahedralGrid good = volume("vtk_regular_linear.vtu");
  const ConsistencyReport r = check(volume("vtk_regular_linear_flipped.vtu"), d);
  const ConsistencyCheck* o = r.find("orientations");
  ASSERT_FALSE(o->passed) << r.summary();
  EXPECT_EQ(o->worst_index, 11);
  EXPECT_NE(o->worst.find("inverted tetrahedron 11 "), std::string::npos) << o->worst;
  EXPECT_FALSE(r.find("facets")->passed);
  EXPECT_NEAR(total_of(r) - total_of(check(good, d)), -2 * tet_volume(good, 11), 1e-12);
}

// A field not linear inside the cells (h = 2 x y + z + 0.3 x z, make_volumes.py): VTK's second
// clip cuts the first clip's wedges and pyramids along their own edges and values each crossing
// linearly along them, so some of its vertices are off the grid's edges, where the data's
// trilinear field is not VTK's. What is true: the orientations pass; every vertex on a grid edge
// or node has its data value in [alpha, beta] (computed here along the edge); the values and
// facet checks fail, each naming a vertex off the grid's edges; the volume differs beyond
// rounding.
TEST(ExternalVolumeVtk, ANonlinearFieldsClipClipDiffersOffTheGridEdgesOnly) {
  const Data d = data("vtk_regular_data.vti", "h");
  const TetrahedralGrid v = volume("vtk_regular_bilinear.vtu");
  const double alpha = 0.5, beta = 1.1, h = 0.25;
  auto field = [](const Vec3& p) { return 2 * p[0] * p[1] + p[2] + 0.3 * p[0] * p[2]; };
  auto on_plane = [&](double x) { return std::fmod(x, h) == 0.0; };
  auto on_grid_edge = [&](const Vec3& p) {
    return int(on_plane(p[0])) + int(on_plane(p[1])) + int(on_plane(p[2])) >= 2;
  };
  std::size_t off = 0;
  for (const Vec3& p : v.points) {
    if (!on_grid_edge(p)) {
      ++off;
      continue;
    }
    // On a grid edge the trilinear interpolant is linear between the edge's nodes.
    int free = 0;
    while (free < 2 && on_plane(p[free])) ++free;
    Vec3 a = p, b = p;
    a[free] = std::floor(p[free] / h) * h;
    b[free] = a[free] + h;
    const double s = (p[free] - a[free]) / h;
    const double f = (1 - s) * field(a) + s * field(b);
    EXPECT_GE(f, alpha - 1e-6) << p[0] << " " << p[1] << " " << p[2];
    EXPECT_LE(f, beta + 1e-6) << p[0] << " " << p[1] << " " << p[2];
  }
  EXPECT_GT(off, 0u);
  const ConsistencyReport r = check(v, d, alpha, beta);
  EXPECT_TRUE(r.find("orientations")->passed) << r.find("orientations")->worst;
  // The named offenders: "vertex N (x, y, z)" and "triangle (x, y, z) (..) (..)".
  auto points_in = [](const std::string& text, std::size_t count) {
    std::vector<Vec3> out;
    std::size_t at = 0;
    while (out.size() < count && (at = text.find('(', at)) != std::string::npos) {
      Vec3 p;
      if (std::sscanf(text.c_str() + at, "(%lf, %lf, %lf)", &p[0], &p[1], &p[2]) == 3) out.push_back(p);
      ++at;
    }
    return out;
  };
  const ConsistencyCheck* values = r.find("values");
  ASSERT_FALSE(values->passed);
  const auto named = points_in(values->worst, 1);
  ASSERT_EQ(named.size(), 1u) << values->worst;
  EXPECT_FALSE(on_grid_edge(named[0])) << values->worst;
  const ConsistencyCheck* facets = r.find("facets");
  ASSERT_FALSE(facets->passed);
  const auto triangle = points_in(facets->worst, 3);
  ASSERT_EQ(triangle.size(), 3u) << facets->worst;
  EXPECT_TRUE(!on_grid_edge(triangle[0]) || !on_grid_edge(triangle[1]) || !on_grid_edge(triangle[2]))
      << facets->worst;
  EXPECT_GT(std::abs(r.find("volume_vs_extraction")->worst_value), 1e-4);
}

// ---- tetrahedral grid

TEST(ExternalVolumeVtk, OnATetrahedralGridTheVolumePassesAndACrackOrAVertexOffTheBoundaryFails) {
  const Data d = data("vtk_tets_data.vtu", "f");
  const TetrahedralGrid v = volume("vtk_tets_linear.vtu");
  const ConsistencyReport r = check(v, d);
  EXPECT_TRUE(r.passed()) << r.summary();
  // Some once-used triangles are on the grid's boundary (the unit cube's faces).
  EXPECT_EQ(r.find("facets")->detail.find("grid 0;"), std::string::npos) << r.find("facets")->detail;
  // A tetrahedron away from the cube's faces dropped: a crack.
  std::size_t inner = 0;
  auto touches_boundary = [&](std::size_t t) {
    for (auto n : v.tets[t])
      for (double x : v.points[n])
        if (x == 0.0 || x == 1.0) return true;
    return false;
  };
  while (touches_boundary(inner)) ++inner;
  TetrahedralGrid cut = v;
  cut.tets.erase(cut.tets.begin() + static_cast<std::ptrdiff_t>(inner));
  const ConsistencyReport c = check(cut, d);
  ASSERT_FALSE(c.find("facets")->passed);
  EXPECT_NE(c.find("facets")->worst.find("a crack"), std::string::npos) << c.find("facets")->worst;
  // A crossing on the face x = 0 moved inwards (still inside [alpha, beta]): its triangles on
  // that face are on no boundary any more.
  TetrahedralGrid moved = v;
  std::size_t p = 0;
  auto on_face_crossing = [&](const Vec3& x) {
    return x[0] == 0.0 && x[1] != 0.0 && x[1] != 1.0 && x[2] != 0.0 && x[2] != 1.0 &&
           std::fmod(x[1], 0.25) != 0.0;
  };
  while (!on_face_crossing(moved.points[p])) ++p;
  for (auto& q : moved.points)
    if (q == v.points[p]) q[0] = 0.01;
  const ConsistencyReport m = check(moved, d);
  ASSERT_FALSE(m.find("facets")->passed) << m.summary();
  EXPECT_NE(m.find("facets")->worst.find("a crack"), std::string::npos) << m.find("facets")->worst;
}

// ---- curvilinear grid

TEST(ExternalVolumeVtk, OnACurvilinearGridTheTopologyPassesAndTheVolumeDiffersByTheCellTable) {
  const Data d = data("vtk_curvilinear_data.vts", "f");
  const TetrahedralGrid v = volume("vtk_curvilinear_linear.vtu");
  const ConsistencyReport r = check(v, d);
  for (const char* name : {"orientations", "facets", "values"})
    EXPECT_TRUE(r.find(name)->passed) << name << ": " << r.find(name)->worst;
  EXPECT_EQ(r.find("facets")->detail.find("grid 0;"), std::string::npos) << r.find("facets")->detail;
  // The sheared cells are not parallelepipeds: VTK's clip table and tviv's 3-cube table join the
  // same edge crossings by other diagonals, so the two piecewise-linear volumes differ, far
  // beyond rounding (1e-13 here) and well within 1e-3 relative.
  const ConsistencyCheck* vol = r.find("volume_vs_extraction");
  EXPECT_FALSE(vol->passed) << vol->detail;
  EXPECT_GT(std::abs(vol->worst_value), 1e-6) << vol->detail;
  EXPECT_TRUE(check(v, d, kAlpha, kBeta, 1e-3).passed()) << check(v, d, kAlpha, kBeta, 1e-3).summary();
}

TEST(ExternalVolumeVtk, OnACurvilinearGridAVertexMovedOffTheIsosurfaceFailsAndOneOutsideIsBadInput) {
  const Data d = data("vtk_curvilinear_data.vts", "f");
  TetrahedralGrid v = volume("vtk_curvilinear_linear.vtu");
  // The vertex with the largest x + 0.7 y + 0.4 z (on f = beta) pushed further that way: f
  // leaves [alpha, beta] there, and its once-used triangles leave f = beta.
  std::size_t far = 0;
  for (std::size_t i = 0; i < v.points.size(); ++i) {
    const auto& p = v.points[i];
    const auto& q = v.points[far];
    if (p[0] + 0.7 * p[1] + 0.4 * p[2] > q[0] + 0.7 * q[1] + 0.4 * q[2]) far = i;
  }
  const Vec3 old = v.points[far];
  TetrahedralGrid moved = v;
  for (auto& p : moved.points)
    if (p == old) p = {old[0] + 0.02, old[1] + 0.01, old[2] + 0.01};
  const ConsistencyReport r = check(moved, d, kAlpha, kBeta, 1e-3);
  ASSERT_FALSE(r.find("values")->passed) << r.summary();
  EXPECT_FALSE(r.find("facets")->passed) << r.summary();
  // Inside the grid's bounding box, but in no cell: node (4, 0, 0) is at (1, 0.16, 0).
  TetrahedralGrid outside = v;
  outside.points[0] = {1.4, 0.05, 0.05};
  try {
    check(outside, d);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inside no cell"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tviv
