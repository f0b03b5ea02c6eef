// Extraction of the 4D interval volume: volumes with independent closed forms, exact vertex
// sharing, joining of step pairs, the tie convention, determinism across thread counts.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <set>

#include "tviv/core/error.hpp"
#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/extract_io.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "volume_fixtures.hpp"

namespace tviv {
namespace {

using test::box;
using test::series_of;

// Relative tolerance for comparing a sum of up to ~1e5 simplex volumes (each exact up to a few
// ulps of its determinant) with a closed form: far above the accumulated rounding (~1e-13),
// far below any missing or doubled simplex (>= 1e-6 of the total here).
constexpr double kVolumeTolerance = 1e-9;

SimplexMesh4 extract(const TimeSeries& s, double alpha, double beta, ExtractStats* st = nullptr,
                     std::size_t first = 0, std::size_t last = ~std::size_t{0}) {
  ExtractOptions o;
  o.alpha = alpha;
  o.beta = beta;
  o.first_step = first;
  o.last_step = last;
  return extract_interval_volume(s, ExtractTables{&test::cube4_table(), &test::prism_table()}, o, st);
}

// Every facet used by at most two simplices; count the ones used once.
std::size_t count_once_facets(const SimplexMesh4& m) {
  const auto f = sorted_facets(m);
  std::size_t once = 0;
  for (std::size_t i = 0; i < f.size();) {
    std::size_t j = i + 1;
    while (j < f.size() && f[j].v == f[i].v) ++j;
    EXPECT_LE(j - i, 2u);
    if (j - i == 1) ++once;
    i = j;
  }
  return once;
}

TEST(ExtractVolume, AllInsideFillsTheSpaceTimeBox) {
  const RegularGrid g = box(4, 2.0);
  const auto s = series_of(g, {0.0, 0.5}, [](const Vec3&, double) { return 1.0; });
  ExtractStats st;
  const auto m = extract(s, 0.0, 2.0, &st);
  EXPECT_EQ(st.cells_visited, 27u);
  EXPECT_EQ(st.cells_crossed, 27u);
  EXPECT_GT(m.simplices.size(), 0u);
  // Every grid node at both steps, nothing else.
  EXPECT_EQ(m.points.size(), 2u * 64u);
  for (const auto& k : m.keys) EXPECT_TRUE(k.is_node());
  EXPECT_NEAR(total_volume4(m), 8.0 * 0.5, 8.0 * 0.5 * kVolumeTolerance);
  for (const auto& sx : m.simplices)
    EXPECT_GT(simplex_volume4(m.points[sx[0]], m.points[sx[1]], m.points[sx[2]], m.points[sx[3]],
                              m.points[sx[4]]),
              0.0);
}

TEST(ExtractVolume, SlabOfAFieldLinearInXAndT) {
  // f = x + t on [0,1]^3 x [0,1]; {0.5 <= x + t <= 1} has (x,t)-area 1/2 - 1/8 = 3/8.
  const RegularGrid g = box(5);
  const auto s = series_of(g, {0.0, 1.0}, [](const Vec3& p, double t) { return p[0] + t; });
  const auto m = extract(s, 0.5, 1.0);
  EXPECT_NEAR(total_volume4(m), 0.375, 0.375 * kVolumeTolerance);
}

TEST(ExtractVolume, SlabOfAGeneralLinearField) {
  // f = x - 2y + 0.5z + 3t over two steps: the slab volume is additive over the step pairs, and
  // the one-pair extractions must sum to the joined one.
  const RegularGrid g = box(4);
  auto f = [](const Vec3& p, double t) { return p[0] - 2 * p[1] + 0.5 * p[2] + 3 * t; };
  const auto s = series_of(g, {0.0, 0.25, 0.6}, f);
  const auto both = extract(s, -0.3, 0.7);
  const auto first = extract(s, -0.3, 0.7, nullptr, 0, 1);
  const auto second = extract(s, -0.3, 0.7, nullptr, 1, 2);
  EXPECT_EQ(both.simplices.size(), first.simplices.size() + second.simplices.size());
  EXPECT_NEAR(total_volume4(both), total_volume4(first) + total_volume4(second), 1e-12);
  // The pairs share the vertices on t = 0.25 exactly once.
  std::set<VertexKey> keys(both.keys.begin(), both.keys.end());
  EXPECT_EQ(keys.size(), both.keys.size());
  std::set<VertexKey> k1(first.keys.begin(), first.keys.end());
  std::set<VertexKey> k2(second.keys.begin(), second.keys.end());
  std::size_t shared = 0;
  for (const auto& k : k1) shared += k2.count(k);
  EXPECT_GT(shared, 0u);
  EXPECT_EQ(both.keys.size(), k1.size() + k2.size() - shared);
}

TEST(ExtractVolume, VerticesAreSharedAndFacetsPairUp) {
  const RegularGrid g = box(6);
  const auto s = series_of(g, {0.0, 1.0}, [](const Vec3& p, double t) {
    return std::sin(5 * p[0]) + std::cos(4 * p[1] + t) + p[2] * p[2];
  });
  const auto m = extract(s, 0.2, 1.1);
  ASSERT_GT(m.simplices.size(), 100u);
  std::set<VertexKey> keys(m.keys.begin(), m.keys.end());
  EXPECT_EQ(keys.size(), m.keys.size());
  count_once_facets(m);
  // Positions are on their edges at the isovalue.
  for (std::size_t i = 0; i < m.keys.size(); ++i)
    if (!m.keys[i].is_node()) { EXPECT_EQ(m.values[i], m.keys[i].level ? 1.1 : 0.2); }
}

TEST(ExtractVolume, ValuesEqualToAnIsovalueFollowTheConvention) {
  // An integer field with many values equal to alpha and beta: no facet used three times, and
  // a node exactly at alpha is inside (a node vertex), one at beta is outside.
  const RegularGrid g = box(5);
  const auto s = series_of(g, {0.0, 1.0}, [](const Vec3& p, double t) {
    return std::round(4 * p[0]) + std::round(4 * p[1]) - std::round(2 * t);
  });
  const auto m = extract(s, 2.0, 4.0);
  ASSERT_GT(m.simplices.size(), 0u);
  count_once_facets(m);
  bool node_at_alpha = false;
  for (std::size_t i = 0; i < m.keys.size(); ++i)
    if (m.keys[i].is_node()) {
      EXPECT_GE(m.values[i], 2.0);
      EXPECT_LT(m.values[i], 4.0);
      node_at_alpha |= m.values[i] == 2.0;
    }
  EXPECT_TRUE(node_at_alpha);
}

TEST(ExtractVolume, TetrahedralGridAllInsideAndLinear) {
  // A cube split into 6 tetrahedra along its 0-7 diagonal (Kuhn), with nodes numbered so that
  // some tets are negatively listed: all-inside gives the cube's volume x dt.
  TetrahedralGrid tg;
  for (int i = 0; i < 8; ++i) tg.points.push_back({double(i & 1), double(i >> 1 & 1), double(i >> 2 & 1)});
  const int perms[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
  for (const auto& p : perms) {
    const int a = p[0], b = a | p[1], c = b | p[2];
    tg.tets.push_back({0, a, b, c});
  }
  const auto s = series_of(tg, {0.0, 2.0}, [](const Vec3&, double) { return 0.5; });
  ExtractStats st;
  const auto m = extract(s, 0.0, 1.0, &st);
  EXPECT_GT(st.cells_flipped, 0u);
  EXPECT_NEAR(total_volume4(m), 2.0, 2.0 * kVolumeTolerance);
  count_once_facets(m);
  const auto lin = series_of(tg, {0.0, 1.0}, [](const Vec3& p, double t) { return p[0] + t; });
  EXPECT_NEAR(total_volume4(extract(lin, 0.5, 1.0)), 0.375, 0.375 * kVolumeTolerance);
}

TEST(ExtractVolume, CurvilinearAffineGridScalesTheVolume) {
  // A sheared, scaled copy of a regular grid: cells are parallelepipeds (affine), so the slab
  // volume scales by |det A|. A mirror image (det < 0) must give the same positive volume.
  for (double mirror : {1.0, -1.0}) {
    const RegularGrid r = box(4);
    CurvilinearGrid c;
    c.dims = r.dims;
    for (std::int64_t i = 0; i < node_count(r); ++i) {
      const Vec3 p = node_position(r, i);
      c.points.push_back({mirror * (2 * p[0] + 0.5 * p[1]), p[1] + 0.25 * p[2], 3 * p[2]});
    }
    // f = u + t in the unit-cube coordinates u (recovered from the node index).
    std::vector<std::vector<double>> fields;
    for (double t : {0.0, 1.0}) {
      std::vector<double> v;
      for (std::int64_t i = 0; i < node_count(r); ++i) v.push_back(node_position(r, i)[0] + t);
      fields.push_back(v);
    }
    const auto s = make_in_memory_series(c, {0.0, 1.0}, fields, "affine");
    ExtractStats st;
    const auto m = extract(s, 0.5, 1.0, &st);
    EXPECT_EQ(st.cells_flipped, mirror < 0 ? 27u : 0u);
    EXPECT_NEAR(total_volume4(m), 0.375 * 6.0, 0.375 * 6.0 * kVolumeTolerance);
  }
}

// Issue 13, item 4: a curvilinear grid of three cells in a row whose node columns sit at
// x = 0, 2, 1, 3. The middle cell is folded (it runs from x = 2 back to x = 1), so the grid
// covers [0, 3] x [0, 1]^2 once with signed multiplicity: 2 - 1 + 2 = 3. Listing every cell by
// the grid's one handedness makes the folded cell's simplices negative and the total 3; listing
// each cell by its own Jacobian (as before) counted it positively, 2 + 1 + 2 = 5. The mirror
// image (a left-handed grid with the same fold) must give +3 too.
TEST(ExtractVolume, FoldedCurvilinearCellCancelsInsteadOfCountingTwice) {
  for (double mirror : {1.0, -1.0}) {
    CurvilinearGrid c;
    c.dims = {4, 2, 2};
    const double column_x[4] = {0, 2, 1, 3};
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 4; ++i) c.points.push_back({mirror * column_x[i], double(j), double(k)});
    EXPECT_EQ(grid_handedness(Grid{c}), mirror > 0 ? 1 : -1);
    const std::vector<double> inside(16, 0.5);
    const auto s = make_in_memory_series(c, {0.0, 1.0}, {inside, inside}, "folded");
    ExtractStats st;
    const auto m = extract(s, 0.0, 1.0, &st);
    EXPECT_EQ(st.cells_folded, 1u);
    EXPECT_EQ(st.cells_flipped, mirror < 0 ? 3u : 0u);
    EXPECT_NEAR(total_volume4(m), 3.0, 3.0 * kVolumeTolerance) << "mirror " << mirror;
    // One listing for all cells: every shared facet is used with opposite orientations.
    const auto f = sorted_facets(m);
    for (std::size_t i = 0; i + 1 < f.size(); ++i)
      if (f[i].v == f[i + 1].v) EXPECT_NE(f[i].sign, f[i + 1].sign) << "simplex " << f[i].simplex;
    // The 3D extraction of one step follows the same policy.
    const TetMesh3 v3 = extract_interval_volume_3d(s.grid(), s.values(0), 0.0, 1.0, test::cube3_table());
    EXPECT_NEAR(total_volume3(v3), 3.0, 3.0 * kVolumeTolerance) << "mirror " << mirror;
  }
}

TEST(ExtractVolume, OutputIsIdenticalAtOneAndTwoThreads) {
  const RegularGrid g = box(9);
  const auto s = series_of(g, {0.0, 0.5, 1.0}, [](const Vec3& p, double t) {
    return std::sin(6 * p[0] + t) * std::cos(5 * p[1]) + p[2];
  });
  ExtractOptions o;
  o.alpha = 0.1;
  o.beta = 0.8;
  o.chunk_cells = 16;  // many chunks, so that the two threads interleave
  SimplexMesh4 one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = extract_interval_volume(s, ExtractTables{&test::cube4_table(), nullptr}, o);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = extract_interval_volume(s, ExtractTables{&test::cube4_table(), nullptr}, o);
  }
  EXPECT_TRUE(identical(one, two));
  o.parallel = false;
  EXPECT_TRUE(identical(one, extract_interval_volume(s, ExtractTables{&test::cube4_table(), nullptr}, o)));
}

TEST(ExtractVolume, BadParametersAreInputErrors) {
  const RegularGrid g = box(3);
  const auto s = series_of(g, {0.0, 1.0}, [](const Vec3&, double) { return 1.0; });
  EXPECT_THROW(extract(s, 2.0, 1.0), InputError);
  EXPECT_THROW(extract(s, std::nan(""), 1.0), InputError);
  EXPECT_THROW(extract(s, 0.0, 1.0, nullptr, 0, 5), InputError);
  EXPECT_THROW(extract(s, 0.0, 1.0, nullptr, 1, 1), InputError);
  ExtractOptions o;
  o.alpha = 0;
  o.beta = 1;
  EXPECT_THROW(extract_interval_volume(s, ExtractTables{}, o), InputError);
}

TEST(ExtractVolume, CaseCodesAndKeys) {
  const double v[4] = {-1.0, 0.0, 0.5, 1.0};  // digits 0, 1, 1, 2 for [0, 1]
  EXPECT_EQ(interval_case_code(v, 0.0, 1.0), 0u + 1 * 3 + 1 * 9 + 2 * 27);
  EXPECT_TRUE(is_trivial_case(0, 8));
  EXPECT_TRUE(is_trivial_case(6560, 8));
  EXPECT_FALSE(is_trivial_case(6559, 8));
  const Polytope cube = make_cube(4);
  std::array<SpaceTimeNode, 16> st;
  for (int i = 0; i < 16; ++i) st[i] = 100 - i;  // descending: keys must still be a < b
  const int e = 3;  // edge 3 of the cube
  const VertexKey k = iso_vertex_key(cube, 2 * e + 1, st);
  EXPECT_LT(k.a, k.b);
  EXPECT_EQ(k.level, 1);
  const VertexKey n = iso_vertex_key(cube, 2 * cube.edge_count() + 5, st);
  EXPECT_TRUE(n.is_node());
  EXPECT_EQ(n.a, 95u);
  const std::int64_t tet[4] = {9, 3, 7, 1};
  const auto o = prism_local_order(tet);
  EXPECT_EQ(o, (std::array<std::int64_t, 4>{1, 3, 7, 9}));
}

}  // namespace
}  // namespace tviv
