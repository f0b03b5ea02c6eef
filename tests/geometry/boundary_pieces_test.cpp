// The boundary classifier on plateaus at alpha (issue 13, item 1): a node whose value equals
// alpha is inside the interval, so a facet holding a node vertex is never an alpha-boundary
// facet. Before the fix such nodes were tagged "on alpha": a simplex dropped inside a plateau at
// alpha opened no crack, and grid-boundary faces inside the plateau landed in the alpha pieces.
#include <gtest/gtest.h>

#include <cmath>

#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/extract.hpp"
#include "volume_fixtures.hpp"

namespace tviv {
namespace {

using test::box;
using test::series_of;

constexpr double kAlpha = 2.0, kBeta = 5.0;

SimplexMesh4 extract(const TimeSeries& s) {
  ExtractOptions o;
  o.alpha = kAlpha;
  o.beta = kBeta;
  return extract_interval_volume(s, ExtractTables{&test::cube4_table(), nullptr}, o);
}

double area(const TriMesh3& m) {
  double a = 0;
  for (const auto& t : m.triangles) {
    const auto &p = m.points[t[0]], &q = m.points[t[1]], &r = m.points[t[2]];
    const double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
    const double v[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
    const double c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    a += 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  }
  return a;
}

TEST(BoundaryPlateau, SimplexDroppedInsideAPlateauAtAlphaIsACrack) {
  // f = alpha on a block around the centre, above beta elsewhere: the block is a plateau at
  // alpha whose inside is all node simplices.
  const auto s = series_of(box(7), {0.0, 1.0}, [](const Vec3& p, double) {
    const bool in = std::abs(p[0] - 0.5) < 0.4 && std::abs(p[1] - 0.5) < 0.4 && std::abs(p[2] - 0.5) < 0.4;
    return in ? kAlpha : 9.0;
  });
  SimplexMesh4 m = extract(s);
  const BoundaryClassifier cls(s.grid_ptr(), 0, 1, kAlpha, kBeta);
  EXPECT_EQ(extract_boundary_pieces(m, cls).unclassified_facets, 0u);
  const std::int64_t drop = test::simplex_inside_plateau(m, kAlpha);
  ASSERT_GE(drop, 0) << "no simplex inside the plateau";
  m.simplices.erase(m.simplices.begin() + drop);
  m.simplex_cell.erase(m.simplex_cell.begin() + drop);
  // Its five facets (four nodes at alpha each) are now used once and lie on no boundary.
  EXPECT_EQ(extract_boundary_pieces(m, cls).unclassified_facets, 5u);
}

TEST(BoundaryPlateau, GridWallsOfAPlateauAreNotAlphaSurfaces) {
  // f = alpha on x <= 1/2, 0 beyond: at both steps the volume is the half box x <= 1/2, its
  // alpha boundary the square x = 1/2 (area 1); the grid walls of the half box are grid
  // boundary, not alpha.
  const auto s = series_of(box(5), {0.0, 1.0}, [](const Vec3& p, double) {
    return p[0] <= 0.5 ? kAlpha : 0.0;
  });
  const SimplexMesh4 m = extract(s);
  const BoundaryClassifier cls(s.grid_ptr(), 0, 1, kAlpha, kBeta);
  const BoundaryPieces b = extract_boundary_pieces(m, cls);
  EXPECT_EQ(b.unclassified_facets, 0u);
  EXPECT_NEAR(total_volume3(b.volume_start), 0.5, 1e-12);
  for (const TriMesh3* surface : {&b.surface_alpha_start, &b.surface_alpha_end}) {
    EXPECT_NEAR(area(*surface), 1.0, 1e-12);
    for (const auto& p : surface->points) EXPECT_EQ(p[0], 0.5);
  }
  // The time-varying alpha isosurface is the square x = 1/2 times [0, 1]: every vertex a crossing.
  EXPECT_GT(b.iso_alpha.tets.size(), 0u);
  for (const auto& p : b.iso_alpha.points) EXPECT_EQ(p[0], 0.5);
}

TEST(BoundaryPlateau, ConstantFieldAtAlphaHasNoAlphaBoundary) {
  // f = alpha everywhere: the volume is the whole space-time box, bounded by the grid walls and
  // the two time steps only.
  const auto s = series_of(box(4), {0.0, 1.0}, [](const Vec3&, double) { return kAlpha; });
  const SimplexMesh4 m = extract(s);
  const BoundaryClassifier cls(s.grid_ptr(), 0, 1, kAlpha, kBeta);
  const BoundaryPieces b = extract_boundary_pieces(m, cls);
  EXPECT_EQ(b.unclassified_facets, 0u);
  EXPECT_GT(b.grid_facets, 0u);
  EXPECT_EQ(b.iso_alpha.tets.size(), 0u);
  EXPECT_EQ(b.surface_alpha_start.triangles.size(), 0u);
  EXPECT_EQ(b.surface_alpha_end.triangles.size(), 0u);
  EXPECT_NEAR(total_volume3(b.volume_start), 1.0, 1e-12);
}

}  // namespace
}  // namespace tviv
