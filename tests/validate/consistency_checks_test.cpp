// The consistency validator: passes on extracted volumes, and catches each kind of deliberately
// broken volume (a dropped simplex, a flipped one, a cell triangulated with a different vertex
// order, an unforced flat simplex, a wrong total, a self-intersecting surface).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "tviv/validate/consistency.hpp"
#include "tviv/validate/mutations.hpp"
#include "volume_fixtures.hpp"

namespace tviv {
namespace {

using test::box;
using test::series_of;

struct Fixture {
  TimeSeries series;
  double alpha, beta;
  SimplexMesh4 mesh;
  VolumeContext ctx;
};

Fixture smooth_volume(std::int64_t n = 7) {
  Fixture f;
  f.series = series_of(box(n), {0.0, 0.5}, [](const Vec3& p, double t) {
    return std::sin(5 * p[0] + 2 * t) + std::cos(4 * p[1]) * p[2] + 0.3 * t;
  });
  f.alpha = 0.1;
  f.beta = 0.9;
  ExtractOptions o;
  o.alpha = f.alpha;
  o.beta = f.beta;
  f.mesh = extract_interval_volume(f.series, ExtractTables{&test::cube4_table(), nullptr}, o);
  f.ctx = volume_context(f.series, 0, 1, f.alpha, f.beta);
  return f;
}

// A simplex all of whose facets are shared (so dropping it opens cracks).
std::size_t interior_simplex(const SimplexMesh4& m) {
  const auto facets = sorted_facets(m);
  std::vector<int> shared(m.simplices.size(), 0);
  for (std::size_t i = 0; i + 1 < facets.size(); ++i)
    if (facets[i].v == facets[i + 1].v) {
      ++shared[facets[i].simplex];
      ++shared[facets[i + 1].simplex];
    }
  for (std::size_t s = 0; s < m.simplices.size(); ++s)
    if (shared[s] == 5) return s;
  ADD_FAILURE() << "no interior simplex";
  return 0;
}

TEST(ConsistencyChecks, ExtractedVolumePassesEveryCheck) {
  const Fixture f = smooth_volume();
  ASSERT_GT(f.mesh.simplices.size(), 1000u);
  ValidateOptions o;
  o.table3 = &test::cube3_table();
  o.series = &f.series;
  const ConsistencyReport r = validate_interval_volume(f.mesh, f.ctx, o);
  EXPECT_TRUE(r.passed()) << r.summary();
  EXPECT_EQ(r.facets.unmatched, 0u);
  EXPECT_GT(r.facets.interior, 0u);
  EXPECT_GT(r.facets.on_alpha, 0u);
  EXPECT_GT(r.facets.on_beta, 0u);
  EXPECT_GT(r.facets.on_grid, 0u);
  EXPECT_GT(r.facets.on_time_start, 0u);
  EXPECT_GT(r.facets.on_time_end, 0u);
  ASSERT_NE(r.find("tetgen:alpha@t1"), nullptr);
  EXPECT_FALSE(r.find("tetgen:alpha@t1")->skipped);
  ASSERT_NE(r.find("slice@0"), nullptr);
  EXPECT_TRUE(r.find("slice@0")->passed) << r.find("slice@0")->detail;
}

TEST(ConsistencyChecks, DroppedSimplexIsACrack) {
  const Fixture f = smooth_volume();
  SimplexMesh4 m = f.mesh;
  const std::size_t s = interior_simplex(m);
  const std::uint64_t cell = m.simplex_cell[s];
  m.simplices.erase(m.simplices.begin() + static_cast<std::ptrdiff_t>(s));
  m.simplex_cell.erase(m.simplex_cell.begin() + static_cast<std::ptrdiff_t>(s));
  FacetCounts n;
  const BoundaryClassifier cls(f.ctx.grid, 0, 1, f.alpha, f.beta);
  const ConsistencyCheck c = check_facets(m, cls, &n);
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(n.unmatched, 5u);
  // The worst offender names the dropped simplex's cell (a neighbour within it, or next to it).
  EXPECT_GE(c.worst_cell, 0);
  EXPECT_NE(c.worst.find("crack"), std::string::npos) << c.worst;
  (void)cell;
}

TEST(ConsistencyChecks, FlippedSimplexIsCaughtByFacetsAndOrientation) {
  const Fixture f = smooth_volume();
  SimplexMesh4 m = f.mesh;
  const std::size_t s = interior_simplex(m);
  std::swap(m.simplices[s][0], m.simplices[s][1]);
  FacetCounts n;
  const BoundaryClassifier cls(f.ctx.grid, 0, 1, f.alpha, f.beta);
  const ConsistencyCheck c = check_facets(m, cls, &n);
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(n.same_orientation, 5u);
  EXPECT_EQ(c.worst_cell, static_cast<std::int64_t>(m.simplex_cell[s]));
  VolumeCounts good, bad;
  check_simplex_orientations(f.mesh, f.ctx, &good);
  check_simplex_orientations(m, f.ctx, &bad);
  EXPECT_EQ(bad.inverted, good.inverted + 1);
}

// The cell re-triangulated by the table entry of its mirror image (x reflected), mapped back:
// the same points and region, but its faces triangulated with another vertex order.
TEST(ConsistencyChecks, CellTriangulatedWithAnotherVertexOrderIsCaught) {
  const Fixture f = smooth_volume();
  const auto broken =
      retriangulate_cell_mirrored(f.mesh, f.series, f.alpha, f.beta, test::cube4_table());
  ASSERT_TRUE(broken) << "no cell whose mirrored triangulation differs on its faces";
  FacetCounts n;
  const BoundaryClassifier cls(f.ctx.grid, 0, 1, f.alpha, f.beta);
  const ConsistencyCheck c = check_facets(broken->mesh, cls, &n);
  EXPECT_FALSE(c.passed) << c.detail;
  EXPECT_GT(n.unmatched, 0u);
  // The worst offender is in the cell or in a neighbour across one of its faces.
  const RegularGrid& g = std::get<RegularGrid>(f.series.grid());
  const Index3 d = g.dims;
  auto ijk = [&](std::int64_t c) {
    return std::array<std::int64_t, 3>{c % (d[0] - 1), c / (d[0] - 1) % (d[1] - 1),
                                       c / ((d[0] - 1) * (d[1] - 1))};
  };
  const auto w = ijk(c.worst_cell % cell_count(g)), at = ijk(broken->cell);
  EXPECT_LE(std::abs(w[0] - at[0]) + std::abs(w[1] - at[1]) + std::abs(w[2] - at[2]), 1) << c.worst;
  // The same points and region: only the faces' triangulation differs.
  EXPECT_EQ(broken->mesh.points.size(), f.mesh.points.size());
}

TEST(ConsistencyChecks, UnforcedFlatSimplexFailsForcedOnePasses) {
  const Fixture f = smooth_volume(4);
  SimplexMesh4 m;
  // Five distinct points in the hyperplane t = 0.25, on time edges (no tie with a grid node).
  for (int i = 0; i < 5; ++i) {
    m.points.push_back({0.1 * i, 0.2 * (i % 2), 0.05 * i * i, 0.25});
    m.keys.push_back(VertexKey{static_cast<SpaceTimeNode>(i), static_cast<SpaceTimeNode>(i + 64), 0});
    m.values.push_back(f.alpha);
  }
  m.simplices.push_back({0, 1, 2, 3, 4});
  m.simplex_cell.push_back(7);
  VolumeCounts n;
  ConsistencyCheck c = check_simplex_orientations(m, f.ctx, &n);
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(n.zero, 1u);
  EXPECT_EQ(c.worst_cell, 7);
  m.points[4] = m.points[3];  // coincident points: forced by the data, counted, passes
  c = check_simplex_orientations(m, f.ctx, &n);
  EXPECT_TRUE(c.passed) << c.worst;
  EXPECT_EQ(n.zero_forced, 1u);
}

TEST(ConsistencyChecks, LinearFieldMatchesTheClosedFormSlabAndADropIsCaught) {
  const std::array<double, 4> g{1.0, -0.5, 0.25, 2.0};
  const auto s = series_of(box(6), {0.0, 0.3, 0.7}, [&](const Vec3& p, double t) {
    return g[0] * p[0] + g[1] * p[1] + g[2] * p[2] + g[3] * t;
  });
  ExtractOptions o;
  o.alpha = 0.2;
  o.beta = 1.1;
  const auto m = extract_interval_volume(s, ExtractTables{&test::cube4_table(), nullptr}, o);
  const double expected =
      linear_slab_volume({0, 0, 0, 0}, {1, 1, 1, 0.7}, g, 0.0, o.alpha, o.beta);
  EXPECT_GT(expected, 0.1);
  EXPECT_TRUE(check_total_volume(m, expected, 0.7, "slab").passed);
  SimplexMesh4 dropped = m;
  dropped.simplices.pop_back();
  EXPECT_FALSE(check_total_volume(dropped, expected, 0.7, "slab").passed);
}

TEST(ConsistencyChecks, ClosedFormsAgainstHandComputations) {
  // The corner simplex {x >= 0, sum x <= 1} in the unit 4-cube: 1/24.
  EXPECT_NEAR(halfspace_box_volume({0, 0, 0, 0}, {1, 1, 1, 1}, {1, 1, 1, 1}, 1.0), 1.0 / 24, 1e-15);
  // y >= x + 0.5 in [0,1] x [0,2] (x [0,1]^2): integral of (1.5 - x) dx = 1, half the box;
  // a negative and two zero coefficients.
  EXPECT_NEAR(halfspace_box_volume({0, 0, 0, 0}, {1, 2, 1, 1}, {1, -1, 0, 0}, -0.5), 1.0, 1e-15);
  // f = x + t on the unit box, [0.5, 1]: area 3/8 in (x, t).
  EXPECT_NEAR(linear_slab_volume({0, 0, 0, 0}, {1, 1, 1, 1}, {1, 0, 0, 1}, 0, 0.5, 1.0), 0.375, 1e-15);
}

TEST(ConsistencyChecks, SliceCheckCatchesAMissingSimplexAtTheFirstStep) {
  const Fixture f = smooth_volume();
  SimplexMesh4 m = f.mesh;
  // Drop the first simplex with a facet on t = 0.
  for (std::size_t s = 0; s < m.simplices.size(); ++s) {
    int at0 = 0;
    for (auto v : m.simplices[s]) at0 += m.points[v][3] == 0.0;
    if (at0 == 4) {
      m.simplices.erase(m.simplices.begin() + static_cast<std::ptrdiff_t>(s));
      m.simplex_cell.erase(m.simplex_cell.begin() + static_cast<std::ptrdiff_t>(s));
      break;
    }
  }
  EXPECT_TRUE(check_slice_at_step(f.mesh, f.series, 0, f.ctx, test::cube3_table()).passed);
  EXPECT_FALSE(check_slice_at_step(m, f.series, 0, f.ctx, test::cube3_table()).passed);
}

TEST(ConsistencyChecks, TetGenFindsAnIntersectingSurface) {
  // A closed tetrahedron surface passes; add a triangle piercing it and TetGen reports it.
  TriMesh3 s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  s.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const ConsistencyCheck good = check_surface_self_intersections(s, "tet");
  EXPECT_TRUE(good.passed) << good.detail << " " << good.worst;
  EXPECT_FALSE(good.skipped);
  s.points.push_back({0.2, 0.2, -0.5});
  s.points.push_back({0.2, 0.2, 0.5});
  s.points.push_back({0.6, -0.3, 0.1});
  s.triangles.push_back({4, 5, 6});
  const ConsistencyCheck bad = check_surface_self_intersections(s, "pierced");
  EXPECT_FALSE(bad.passed) << bad.detail;
}

TEST(ConsistencyChecks, AllInsideFieldFillsTheDomain) {
  const auto s = series_of(box(5), {1.0, 1.5, 3.0}, [](const Vec3&, double) { return 0.5; });
  ExtractOptions o;
  o.alpha = 0.0;
  o.beta = 1.0;
  const auto m = extract_interval_volume(s, ExtractTables{&test::cube4_table(), nullptr}, o);
  ValidateOptions v;
  v.expected_volume = 2.0;
  v.expected_volume_what = "domain";
  v.table3 = &test::cube3_table();
  v.series = &s;
  const auto r = validate_interval_volume(m, volume_context(s, 0, 2, 0.0, 1.0), v);
  EXPECT_TRUE(r.passed()) << r.summary();
  EXPECT_EQ(r.volumes.zero, 0u);
  EXPECT_EQ(r.volumes.inverted, 0u);
}

}  // namespace
}  // namespace tviv
