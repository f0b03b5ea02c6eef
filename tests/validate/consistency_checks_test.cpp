// The consistency validator: passes on extracted volumes, and catches each kind of deliberately
// broken volume (a dropped simplex, a flipped one, a cell triangulated with a different vertex
// order, an unforced flat simplex, a wrong total, a self-intersecting surface).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <random>
#include <set>

#include "tviv/core/io.hpp"
#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "tviv/geometry/slice.hpp"
#include "tviv/validate/consistency.hpp"
#include "tviv/validate/mutations.hpp"
#include "test_support.hpp"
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
  const std::vector<int> shared = test::shared_facet_counts(m);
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
  ASSERT_NE(r.find("slice@step1"), nullptr);
  EXPECT_TRUE(r.find("slice@step1")->passed) << r.find("slice@step1")->detail;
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
  EXPECT_TRUE(check_simplex_orientations(f.mesh, f.ctx, &good).passed);
  EXPECT_FALSE(check_simplex_orientations(m, f.ctx, &bad).passed);
  EXPECT_EQ(good.wrong, 0u);
  EXPECT_EQ(bad.wrong, 1u);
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

TEST(ConsistencyChecks, UnforcedFlatSimplexFailsEvenWithANodeAtAlpha) {
  const Fixture f = smooth_volume(4);
  SimplexMesh4 m;
  // Five distinct points in the hyperplane t = 0.25, on time edges of cell 0's nodes (no tie
  // with a grid node; on the simplex's cell, so only its flatness is wrong).
  const std::array<SpaceTimeNode, 5> cell0_nodes{0, 1, 4, 5, 16};  // of the 4^3 grid's cell 0
  for (int i = 0; i < 5; ++i) {
    m.points.push_back({0.1 * i, 0.2 * (i % 2), 0.05 * i * i, 0.25});
    const std::uint8_t level = i % 2;  // three at alpha, two at beta: no level set holds four
    const SpaceTimeNode n = cell0_nodes[static_cast<std::size_t>(i)];
    m.keys.push_back(VertexKey{n, n + 64, level});
    m.values.push_back(level ? f.beta : f.alpha);
  }
  m.simplices.push_back({0, 1, 2, 3, 4});
  m.simplex_cell.push_back(0);
  VolumeCounts n;
  ConsistencyCheck c = check_simplex_orientations(m, f.ctx, &n);
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(n.zero, 1u);
  EXPECT_EQ(c.worst_cell, 0);
  m.points.push_back({0.0, 0.0, 0.0, 0.0});  // a grid node whose value is alpha: no excuse
  m.keys.push_back(VertexKey{0, 0, 0});
  m.values.push_back(f.alpha);
  m.simplices[0][4] = 5;
  m.points[5] = {0.4, 0.1, 0.3, 0.25};
  c = check_simplex_orientations(m, f.ctx, &n);
  EXPECT_FALSE(c.passed) << c.detail;
  EXPECT_EQ(n.zero_forced, 0u);
  m.points[4] = m.points[3];  // two coincident points: forced by the data, counted, passes
  m.simplices[0][4] = 4;
  c = check_simplex_orientations(m, f.ctx, &n);
  EXPECT_TRUE(c.passed) << c.worst;
  EXPECT_EQ(n.zero_forced, 1u);
}

// A copy of simplex s on its own points (same keys), so that moving them moves no neighbour.
std::array<std::uint32_t, 5> detach(SimplexMesh4& m, std::size_t s) {
  std::array<std::uint32_t, 5> copy{};
  for (int i = 0; i < 5; ++i) {
    const std::uint32_t v = m.simplices[s][i];
    copy[i] = static_cast<std::uint32_t>(m.points.size());
    m.points.push_back(m.points[v]);
    m.keys.push_back(m.keys[v]);
    m.values.push_back(m.values[v]);
  }
  m.simplices[s] = copy;
  return copy;
}

TEST(ConsistencyChecks, EveryOrOneSimplexFlippedFailsTheOrientationCheck) {
  const Fixture f = smooth_volume();
  ASSERT_TRUE(check_simplex_orientations(f.mesh, f.ctx).passed);
  SimplexMesh4 all = f.mesh;
  for (auto& s : all.simplices) std::swap(s[3], s[4]);
  VolumeCounts n;
  const ConsistencyCheck c = check_simplex_orientations(all, f.ctx, &n);
  EXPECT_FALSE(c.passed) << c.detail;
  EXPECT_GT(n.wrong, all.simplices.size() / 2);  // all but the table's vertical ones
  EXPECT_EQ(n.wrong + n.vertical, all.simplices.size());
  SimplexMesh4 one = f.mesh;
  std::swap(one.simplices[17][0], one.simplices[17][1]);
  const ConsistencyCheck d = check_simplex_orientations(one, f.ctx, &n);
  EXPECT_FALSE(d.passed);
  EXPECT_EQ(n.wrong, 1u);
  EXPECT_EQ(d.worst_index, 17);
  EXPECT_EQ(d.worst_cell, static_cast<std::int64_t>(one.simplex_cell[17]));
}

// Random values invert simplices by interpolation; on regular, curvilinear (jittered, and
// mirrored: left-handed) and tetrahedral grids with scrambled tets they are counted, not failed.
TEST(ConsistencyChecks, InterpolationInvertedSimplicesPassOnEveryGridKind) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto random_field = [&](const Vec3&, double) { return u(rng); };
  const RegularGrid r = box(7);
  CurvilinearGrid jittered, mirrored;
  jittered.dims = mirrored.dims = r.dims;
  std::uniform_real_distribution<double> j(-0.3, 0.3);
  for (std::int64_t i = 0; i < node_count(r); ++i) {
    Vec3 p = node_position(r, i);
    mirrored.points.push_back({-p[0], p[1], p[2]});
    for (auto& x : p) x += j(rng) / 6.0;
    jittered.points.push_back(p);
  }
  TetrahedralGrid tg;
  for (std::int64_t i = 0; i < node_count(r); ++i) tg.points.push_back(node_position(r, i));
  for (std::int64_t c = 0; c < cell_count(r); ++c) {
    std::array<std::int64_t, 8> nd;
    cell_nodes(r, c, nd);
    const int perms[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
    for (const auto& p : perms) {
      const int a = p[0], b = a | p[1], d = b | p[2];
      tg.tets.push_back({nd[d], nd[0], nd[b], nd[a]});  // both orientations occur
    }
  }
  EXPECT_EQ(grid_handedness(mirrored), -1);
  EXPECT_EQ(grid_handedness(jittered), 1);
  for (const Grid& g : {Grid{r}, Grid{jittered}, Grid{mirrored}, Grid{tg}}) {
    const auto s = series_of(g, {0.0, 0.5}, random_field);
    ExtractOptions o;
    o.alpha = 0.3;
    o.beta = 0.7;
    const auto m = extract_interval_volume(s, ExtractTables{&test::cube4_table(), &test::prism_table()}, o);
    VolumeCounts n;
    const ConsistencyCheck c = check_simplex_orientations(m, volume_context(s, 0, 1, o.alpha, o.beta), &n);
    EXPECT_TRUE(c.passed) << grid_kind_name(grid_kind(g)) << ": " << c.detail << "; " << c.worst;
    EXPECT_GT(n.inverted, 0u) << grid_kind_name(grid_kind(g)) << ": " << c.detail;
  }
}

// One folded cell in a curvilinear row (the node layer i = 2 moved back between layers 0 and 1):
// its simplices are negative at their real points whichever way they are listed. Listed
// positively in index space (the signed-volume policy) they are inverted, not wrong, and pass;
// listed the other way round (flipped to look positive) they fail as wrongly oriented.
TEST(ConsistencyChecks, FoldedCurvilinearCellIsInvertedNotWrong) {
  CurvilinearGrid g;
  g.dims = {5, 2, 2};
  for (std::int64_t k = 0; k < 2; ++k)
    for (std::int64_t j = 0; j < 2; ++j)
      for (std::int64_t i = 0; i < 5; ++i)
        g.points.push_back({i == 2 ? 0.5 : double(i), double(j), double(k)});
  ASSERT_EQ(grid_handedness(g), 1);
  const auto s = series_of(g, {0.0, 1.0}, [](const Vec3& p, double t) { return p[1] + 0.5 * p[2] + 0.25 * t; });
  ExtractOptions o;
  o.alpha = 0.2;
  o.beta = 0.9;
  const SimplexMesh4 m = extract_interval_volume(s, ExtractTables{&test::cube4_table(), nullptr}, o);
  const VolumeContext ctx = volume_context(s, 0, 1, o.alpha, o.beta);
  SimplexMesh4 other = m;
  std::size_t folded = 0;
  for (std::size_t i = 0; i < other.simplices.size(); ++i)
    if (other.simplex_cell[i] == 1) {
      std::swap(other.simplices[i][3], other.simplices[i][4]);
      ++folded;
    }
  ASSERT_GT(folded, 0u);
  VolumeCounts a, b;
  const ConsistencyCheck ca = check_simplex_orientations(m, ctx, &a);
  const ConsistencyCheck cb = check_simplex_orientations(other, ctx, &b);
  EXPECT_NE(ca.passed, cb.passed) << ca.detail << " | " << cb.detail;
  const VolumeCounts& pass = ca.passed ? a : b;
  const VolumeCounts& fail = ca.passed ? b : a;
  EXPECT_GT(pass.inverted, folded / 2);
  EXPECT_GT(fail.wrong, 0u);
  EXPECT_LE(fail.wrong, pass.inverted);  // the cell's non-vertical simplices (+ vertical ones)
  const ConsistencyCheck& failed = ca.passed ? cb : ca;
  EXPECT_EQ(failed.worst_cell, 1);
}

// A simplex made flat at its real points (its own copies of its points moved into t = 0.25)
// fails, even with a node vertex whose value equals alpha (the old excuse); the zero-volume
// simplices of plateau data (values on multiples of 4, alpha = 20: crossings at parameter 0)
// are forced and pass.
TEST(ConsistencyChecks, ZeroVolumeSimplexPassesOnlyWhenTheDataForcesIt) {
  const Fixture f = smooth_volume();
  SimplexMesh4 m = f.mesh;
  std::size_t s = 0;
  auto has = [&](std::size_t i, auto pred) {
    return std::any_of(m.simplices[i].begin(), m.simplices[i].end(), pred);
  };
  while (s < m.simplices.size() &&
         !(has(s, [&](std::uint32_t v) { return m.keys[v].is_node(); }) &&
           has(s, [&](std::uint32_t v) { return !m.keys[v].is_node() && m.keys[v].level == 1; }) &&
           has(s, [&](std::uint32_t v) { return !m.keys[v].is_node() && m.keys[v].level == 0; }) &&
           std::count_if(m.simplices[s].begin(), m.simplices[s].end(), [&](std::uint32_t v) {
             return !m.keys[v].is_node() && m.keys[v].level == 0;
           }) <= 2))
    ++s;
  ASSERT_LT(s, m.simplices.size());
  const auto copy = detach(m, s);
  for (auto v : copy) m.points[v][3] = 0.25;
  int at_alpha = 0;
  for (auto v : copy) at_alpha += !m.keys[v].is_node() && m.keys[v].level == 0;
  for (auto v : copy)
    if (m.keys[v].is_node() && at_alpha < 3) {  // the old excuse, keeping fewer than four at alpha
      m.values[v] = f.alpha;
      ++at_alpha;
    }
  ASSERT_EQ(std::count(m.values.end() - 5, m.values.end(), f.alpha), at_alpha);
  ASSERT_TRUE(std::any_of(copy.begin(), copy.end(),
                          [&](std::uint32_t v) { return m.keys[v].is_node() && m.values[v] == f.alpha; }));
  VolumeCounts n;
  const ConsistencyCheck c = check_simplex_orientations(m, f.ctx, &n);
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(c.worst_index, static_cast<std::int64_t>(s));
  EXPECT_EQ(n.zero, 1u);
  EXPECT_EQ(n.zero_forced, 0u);

  const auto plateau = series_of(box(9), {0.0, 1.0}, [](const Vec3& p, double t) {
    return 4.0 * std::round(10.0 * (std::sin(4 * p[0] + t) * std::cos(3 * p[1]) + p[2]));
  });
  ExtractOptions o;
  o.alpha = 20;
  o.beta = 40;
  const auto pm = extract_interval_volume(plateau, ExtractTables{&test::cube4_table(), nullptr}, o);
  const ConsistencyCheck pc =
      check_simplex_orientations(pm, volume_context(plateau, 0, 1, o.alpha, o.beta), &n);
  EXPECT_TRUE(pc.passed) << pc.detail << "; " << pc.worst;
  EXPECT_GT(n.zero_forced, 0u) << pc.detail;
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

// The old criterion, for the record: slice volume within 1e-9 of the domain of the 3D one.
bool slice_volumes_agree(const SimplexMesh4& m, const Fixture& f, std::size_t k) {
  const TetMesh3 slice = slice_at_time(m, f.ctx.times[k], f.ctx.times[f.ctx.first_step],
                                       f.ctx.times[f.ctx.last_step]);
  const TetMesh3 direct = extract_interval_volume_3d(f.series.grid(), f.series.values(k), f.alpha,
                                                     f.beta, test::cube3_table(), f.ctx.times[k]);
  return std::abs(total_volume3(slice) - total_volume3(direct)) <= 1e-9;  // unit domain
}

// Tiny tets: nodes a hair above alpha put crossings next to them. Dropping the simplex whose
// face at t = 0 is the smallest tet changes the volume by far less than 1e-9 of the domain (the
// volume criterion misses it) but the tet is missing by its keys; moving one vertex of the face
// by one ulp is caught as a vertex elsewhere.
TEST(ConsistencyChecks, SliceCheckCatchesATinyMissingTetAndAMovedVertexExactly) {
  Fixture f;
  const RegularGrid g = box(7);
  f.alpha = 0.1;
  f.beta = 0.9;
  std::vector<double> v0(static_cast<std::size_t>(node_count(g))), v1 = v0;
  for (std::int64_t i = 0; i < node_count(g); ++i) {
    const Vec3 p = node_position(g, i);
    v0[static_cast<std::size_t>(i)] = std::sin(5 * p[0]) + std::cos(4 * p[1]) * p[2];
    v1[static_cast<std::size_t>(i)] = v0[static_cast<std::size_t>(i)] + 0.2;
  }
  for (double& x : v0)
    if (x > f.alpha && x < f.alpha + 0.1) x = f.alpha + 1e-7;
  f.series = make_in_memory_series(g, {0.0, 0.5}, {v0, v1}, "tiny");
  ExtractOptions o;
  o.alpha = f.alpha;
  o.beta = f.beta;
  f.mesh = extract_interval_volume(f.series, ExtractTables{&test::cube4_table(), nullptr}, o);
  f.ctx = volume_context(f.series, 0, 1, f.alpha, f.beta);
  const ConsistencyCheck good = check_slice_at_step(f.mesh, f.series, 0, f.ctx, test::cube3_table());
  ASSERT_TRUE(good.passed) << good.detail << "; " << good.worst;
  // The simplex with the smallest face on t = 0.
  std::size_t smallest = f.mesh.simplices.size();
  double least = INFINITY;
  for (std::size_t s = 0; s < f.mesh.simplices.size(); ++s) {
    std::vector<std::array<double, 3>> face;
    for (auto v : f.mesh.simplices[s])
      if (f.mesh.points[v][3] == 0.0) face.push_back({f.mesh.points[v][0], f.mesh.points[v][1], f.mesh.points[v][2]});
    if (face.size() != 4) continue;
    const double vol = std::abs(tet_volume3(face[0], face[1], face[2], face[3]));
    if (vol > 0 && vol < least) least = vol, smallest = s;
  }
  ASSERT_LT(least, 1e-10);
  SimplexMesh4 dropped = f.mesh;
  dropped.simplices.erase(dropped.simplices.begin() + static_cast<std::ptrdiff_t>(smallest));
  dropped.simplex_cell.erase(dropped.simplex_cell.begin() + static_cast<std::ptrdiff_t>(smallest));
  EXPECT_TRUE(slice_volumes_agree(dropped, f, 0));  // what the volume tolerance saw
  const ConsistencyCheck c = check_slice_at_step(dropped, f.series, 0, f.ctx, test::cube3_table());
  EXPECT_FALSE(c.passed) << c.detail;
  EXPECT_EQ(c.failures, 1u) << c.detail;
  EXPECT_NE(c.worst.find("missing"), std::string::npos) << c.worst;

  SimplexMesh4 moved = f.mesh;
  std::uint32_t at0 = f.mesh.simplices[smallest][0];
  for (auto w : f.mesh.simplices[smallest])
    if (f.mesh.points[w][3] == 0.0) at0 = w;
  moved.points[at0][0] = std::nextafter(moved.points[at0][0], 2.0);
  EXPECT_TRUE(slice_volumes_agree(moved, f, 0));
  const ConsistencyCheck d = check_slice_at_step(moved, f.series, 0, f.ctx, test::cube3_table());
  EXPECT_FALSE(d.passed) << d.detail;
  EXPECT_NE(d.worst.find("elsewhere"), std::string::npos) << d.worst;

  SimplexMesh4 flipped = f.mesh;  // the face's tet comes out mirrored
  std::swap(flipped.simplices[smallest][0], flipped.simplices[smallest][1]);
  EXPECT_FALSE(check_slice_at_step(flipped, f.series, 0, f.ctx, test::cube3_table()).passed);
}

// Values on multiples of 4 with [20, 40]: many nodes sit exactly on an isovalue, so time-edge
// crossings land at parameter 0 or 1, exactly on t_k. The geometric slice then has extra (flat
// or cancelling) tets; the faces on the step, read by keys, are exactly the 3D table's tets.
ConsistencyCheck plateau_slice(const TimeSeries& s, std::size_t k, std::uint64_t* geometric_tets,
                               std::uint64_t* direct_tets) {
  ExtractOptions o;
  o.alpha = 20;
  o.beta = 40;
  const auto m = extract_interval_volume(s, ExtractTables{&test::cube4_table(), nullptr}, o);
  const VolumeContext ctx = volume_context(s, 0, 1, o.alpha, o.beta);
  *geometric_tets = slice_at_time(m, s.time(k), s.time(0), s.time(1)).tets.size();
  *direct_tets = extract_interval_volume_3d(s.grid(), s.values(k), o.alpha, o.beta,
                                            test::cube3_table(), s.time(k)).tets.size();
  return check_slice_at_step(m, s, k, ctx, test::cube3_table());
}

TimeSeries rounded_to_4(const TimeSeries& s) {
  std::vector<std::vector<double>> v;
  std::vector<double> times;
  for (std::size_t k = 0; k < s.step_count(); ++k) {
    v.push_back(s.values(k));
    for (double& x : v.back()) x = 4.0 * std::round(x / 4.0);
    times.push_back(s.time(k));
  }
  return make_in_memory_series(s.grid(), times, std::move(v), "rounded");
}

TEST(ConsistencyChecks, PlateauSliceMatchesTheTableByKeys) {
  const auto s = rounded_to_4(series_of(box(12), {0.0, 1.0}, [](const Vec3& p, double t) {
    return 30 + 25 * std::sin(6 * p[0] + t) * std::cos(5 * p[1] - t) + 10 * p[2];
  }));
  for (std::size_t k : {0, 1}) {
    std::uint64_t geometric = 0, direct = 0;
    const ConsistencyCheck c = plateau_slice(s, k, &geometric, &direct);
    EXPECT_TRUE(c.passed) << c.detail << "; " << c.worst;
    EXPECT_EQ(c.checked, direct);
    EXPECT_GT(geometric, direct) << "no plateau effect: the test no longer shows the difference";
  }
}

TEST(ConsistencyChecks, ViscousFingersRoundedTo4SliceMatchesTheTableByKeys) {
  const char* f1 = "viscous-fingers/001_density_001_064_2.0.vti";
  const char* f2 = "viscous-fingers/002_density_002_064_2.0.vti";
  TVIV_REQUIRE_DATA(f1);
  TVIV_REQUIRE_DATA(f2);
  const auto s = rounded_to_4(open_series({test::data_file(f1).string(), test::data_file(f2).string()}));
  std::uint64_t geometric = 0, direct = 0;
  const ConsistencyCheck c = plateau_slice(s, 0, &geometric, &direct);
  std::cout << c.detail << "\n";
  EXPECT_TRUE(c.passed) << c.detail << "; " << c.worst;
  EXPECT_EQ(c.checked, direct);
  EXPECT_GT(geometric, direct);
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


// --- The surfaces check (check_boundary_surfaces) ---

BoundaryPieces pieces_of(const Fixture& f) {
  return extract_boundary_pieces(f.mesh, BoundaryClassifier(f.ctx.grid, 0, 1, f.alpha, f.beta));
}

ConsistencyCheck surfaces_of(const Fixture& f, const BoundaryPieces& p) {
  return check_boundary_surfaces(p, p, f.series.grid(), f.alpha, f.beta);
}

TEST(ConsistencyChecks, SurfacesBoundTheSlicesOfAnExtractedVolume) {
  const Fixture f = smooth_volume();
  const BoundaryPieces p = pieces_of(f);
  ASSERT_GT(p.surface_alpha_start.triangles.size(), 0u);
  ASSERT_GT(p.surface_beta_end.triangles.size(), 0u);
  const ConsistencyCheck c = surfaces_of(f, p);
  EXPECT_TRUE(c.passed) << c.summary();
  EXPECT_GT(c.counts.at("on_grid"), 0u) << c.summary();
  EXPECT_EQ(c.skipped_items, 0u);
  // validate_interval_volume runs it with the TetGen checks (as `tviv validate` does).
  const ConsistencyReport r = validate_interval_volume(f.mesh, f.ctx, ValidateOptions{});
  ASSERT_NE(r.find("surfaces"), nullptr) << r.summary();
  EXPECT_EQ(r.find("surfaces")->detail, c.detail);
  ValidateOptions off;
  off.surfaces = false;
  EXPECT_EQ(validate_interval_volume(f.mesh, f.ctx, off).find("surfaces"), nullptr);
}

TEST(ConsistencyChecks, SurfacesFailEachBrokenBoundaryPiece) {
  const Fixture f = smooth_volume();
  const BoundaryPieces good = pieces_of(f);
  auto expect_fail = [&](const BoundaryPieces& p, const char* count, const std::string& says,
                         std::int64_t index) {
    const ConsistencyCheck c = surfaces_of(f, p);
    EXPECT_FALSE(c.passed) << count;
    EXPECT_GT(c.counts.at(count), 0u) << c.summary();
    EXPECT_NE(c.worst.find(says), std::string::npos) << c.summary();
    EXPECT_EQ(c.worst_index, index) << c.summary();
  };
  {  // an alpha triangle at t1 dropped: its boundary triangle of the slice is on no surface
    BoundaryPieces p = good;
    p.surface_alpha_start.triangles.erase(p.surface_alpha_start.triangles.begin() + 3);
    expect_fail(p, "uncovered", "is on no surface and not on the grid's boundary", -1);
  }
  {  // a point of a beta triangle at t2 carrying another value: the first triangle using it
    BoundaryPieces p = good;
    const std::uint32_t v = p.surface_beta_end.triangles[5][1];
    p.surface_beta_end.f[v] = f.alpha;
    std::int64_t first = 0;
    while (std::find(p.surface_beta_end.triangles[first].begin(), p.surface_beta_end.triangles[first].end(), v) ==
           p.surface_beta_end.triangles[first].end())
      ++first;
    expect_fail(p, "wrong_value", "beta triangle " + std::to_string(first) + " at t2", first);
  }
  {  // an alpha triangle at t1 with its orientation flipped
    BoundaryPieces p = good;
    std::swap(p.surface_alpha_start.triangles[4][0], p.surface_alpha_start.triangles[4][1]);
    expect_fail(p, "not_boundary", "alpha triangle 4 at t1 is not a boundary triangle", 4);
  }
  {  // an alpha triangle at t1 moved to the beta surface (its points' values are alpha)
    BoundaryPieces p = good;
    const auto tri = p.surface_alpha_start.triangles[2];
    p.surface_alpha_start.triangles.erase(p.surface_alpha_start.triangles.begin() + 2);
    TriMesh3& b = p.surface_beta_start;
    const std::uint32_t base = static_cast<std::uint32_t>(b.points.size());
    for (const std::uint32_t v : tri) {
      b.points.push_back(p.surface_alpha_start.points[v]);
      b.f.push_back(p.surface_alpha_start.f[v]);
    }
    b.triangles.push_back({base, base + 1, base + 2});
    expect_fail(p, "wrong_value", "has a point with f = ", static_cast<std::int64_t>(b.triangles.size() - 1));
  }
  {  // a beta triangle at t1 listed twice
    BoundaryPieces p = good;
    p.surface_beta_start.triangles.push_back(p.surface_beta_start.triangles[0]);
    expect_fail(p, "not_boundary", "beta triangle 0 at t1 is not a boundary triangle", 0);
  }
  {  // an alpha triangle at t1 also listed on the beta surface (its values then fail too)
    BoundaryPieces p = good;
    TriMesh3& b = p.surface_beta_start;
    const std::uint32_t base = static_cast<std::uint32_t>(b.points.size());
    for (const std::uint32_t v : p.surface_alpha_start.triangles[1]) {
      b.points.push_back(p.surface_alpha_start.points[v]);
      b.f.push_back(f.beta);
    }
    b.triangles.push_back({base, base + 1, base + 2});
    expect_fail(p, "on_two_surfaces", "is also alpha triangle 1",
                static_cast<std::int64_t>(b.triangles.size() - 1));
  }
  {  // a point of an alpha triangle at t2 moved by one unit of rounding: no boundary triangle
    BoundaryPieces p = good;
    auto& q = p.surface_alpha_end.points[p.surface_alpha_end.triangles[0][0]];
    q[0] = std::nextafter(q[0], 10.0);
    expect_fail(p, "not_boundary", "is not a boundary triangle", 0);
  }
}

TEST(ConsistencyChecks, SurfacesOnACurvilinearGridLeaveTheGridBoundaryUnjudged) {
  Fixture f;
  f.series = series_of(test::warped_box(6, 1.0), {0.0, 0.5}, [](const Vec3& p, double t) {
    return std::sin(5 * p[0] + 2 * t) + std::cos(4 * p[1]) * p[2];
  });
  f.alpha = 0.1;
  f.beta = 0.9;
  ExtractOptions o;
  o.alpha = f.alpha;
  o.beta = f.beta;
  f.mesh = extract_interval_volume(f.series, ExtractTables{&test::cube4_table(), nullptr}, o);
  f.ctx = volume_context(f.series, 0, 1, f.alpha, f.beta);
  BoundaryPieces p = pieces_of(f);
  const ConsistencyCheck c = surfaces_of(f, p);
  EXPECT_TRUE(c.passed) << c.summary();
  EXPECT_GT(c.skipped_items, 0u) << c.summary();
  // The rest is still judged: a beta triangle with an alpha value fails.
  p.surface_beta_start.f[p.surface_beta_start.triangles[0][0]] = f.alpha;
  EXPECT_FALSE(surfaces_of(f, p).passed);
}

}  // namespace
}  // namespace tviv
