// Table generation: polytope structure, known small entries, orientation, determinism.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <set>

#include "tviv/core/error.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "tviv/geometry/table_cache.hpp"
#include "tviv/geometry/table_generation.hpp"
#include "../../geometry/src/table/hull.hpp"

namespace tviv {
namespace {

// det of the rows (exact: small integers, Bareiss fraction-free elimination).
long long det_int(std::vector<std::vector<long long>> m) {
  const int n = static_cast<int>(m.size());
  long long sign = 1, prev = 1;
  for (int k = 0; k < n - 1; ++k) {
    if (m[k][k] == 0) {
      int r = k + 1;
      while (r < n && m[r][k] == 0) ++r;
      if (r == n) return 0;
      std::swap(m[k], m[r]);
      sign = -sign;
    }
    for (int i = k + 1; i < n; ++i)
      for (int j = k + 1; j < n; ++j) m[i][j] = (m[i][j] * m[k][k] - m[i][k] * m[k][j]) / prev;
    prev = m[k][k];
  }
  return sign * m[n - 1][n - 1];
}

TEST(TablePolytope, CubeSimplexPrismCounts) {
  for (int d = 1; d <= 5; ++d) {
    const Polytope c = make_cube(d);
    EXPECT_EQ(c.vertex_count(), 1 << d);
    EXPECT_EQ(c.edge_count(), d * (1 << (d - 1)));
    EXPECT_EQ(static_cast<int>(c.facets.size()), 2 * d);
    const Polytope s = make_simplex(d);
    EXPECT_EQ(s.vertex_count(), d + 1);
    EXPECT_EQ(s.edge_count(), d * (d + 1) / 2);
    EXPECT_EQ(static_cast<int>(s.facets.size()), d + 1);
  }
  const Polytope p = make_prism(make_simplex(3));
  EXPECT_EQ(p.vertex_count(), 8);
  EXPECT_EQ(p.edge_count(), 6 + 6 + 4);
  EXPECT_EQ(static_cast<int>(p.facets.size()), 6);
  EXPECT_EQ(p.vertices[5], (std::vector<int>{2, 0, 0, 2}));
  // Cube edge order: direction, then lower vertex.
  const Polytope c3 = make_cube(3);
  EXPECT_EQ(c3.edges[4], (std::array<int, 2>{0, 2}));
  EXPECT_EQ(c3.edges[8], (std::array<int, 2>{0, 4}));
  EXPECT_THROW(make_cube(0), InputError);
}

TEST(TableGeneration, CubeCornerTriangle) {
  const Polytope c = make_cube(3);
  const TableEntry e = generate_entry<HullFilteredExactKernel>(c, TableType::isosurface, 1);
  ASSERT_EQ(e.simplex_dim, 2);
  ASSERT_EQ(e.simplex_count(), 1u);
  std::multiset<int> codes(e.vertices.begin(), e.vertices.end());
  EXPECT_EQ(codes, (std::multiset<int>{0, 4, 8}));
  // Orientation: the + vertex 0 is on the positive side.
  auto mid = iso_vertex_midpoints(c, TableType::isosurface);
  std::vector<std::vector<long long>> m;
  for (int i = 1; i < 3; ++i) {
    std::vector<long long> r;
    for (int j = 0; j < 3; ++j) r.push_back(mid[e.vertices[i]][j] - mid[e.vertices[0]][j]);
    m.push_back(r);
  }
  std::vector<long long> r;
  for (int j = 0; j < 3; ++j) r.push_back(c.vertices[0][j] - mid[e.vertices[0]][j]);
  m.push_back(r);
  EXPECT_GT(det_int(m), 0);
}

TEST(TableGeneration, EmptyAndFullCasesHaveNoSimplices) {
  const Polytope c = make_cube(4);
  EXPECT_EQ(generate_entry<HullFilteredExactKernel>(c, TableType::isosurface, 0).simplex_count(), 0u);
  EXPECT_EQ(generate_entry<HullFilteredExactKernel>(c, TableType::isosurface, 65535).simplex_count(), 0u);
  EXPECT_EQ(generate_entry<HullFilteredExactKernel>(c, TableType::interval, 0).simplex_count(), 0u);
  EXPECT_THROW(generate_entry<HullFilteredExactKernel>(c, TableType::isosurface, 65536), InputError);
}

// Issue 13, item 7: a flat hull used to give no facets, i.e. a silently empty entry. The table
// construction never makes one, so the hull step now throws a logic error that says what it met.
template <class Kernel>
void expect_flat_hull_throws() {
  std::vector<int> out;
  // Four coplanar points of R^3 (z = 0) and two points of R^3 (fewer than dim + 1).
  const std::vector<int> square{0, 0, 0, 2, 0, 0, 0, 2, 0, 2, 2, 0};
  const std::vector<std::uint64_t> masks(4, 0);
  try {
    detail::hull_boundary_facets<Kernel>(3, square, 4, masks, out);
    ADD_FAILURE() << "a flat hull gave " << out.size() << " facet indices and no error";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("flat hull"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("spanning 2 of 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(detail::hull_boundary_facets<Kernel>(3, {0, 0, 0, 2, 0, 0}, 2, {0, 0}, out),
               std::logic_error);
  // No points at all is the empty case, not an error.
  detail::hull_boundary_facets<Kernel>(3, {}, 0, {}, out);
  EXPECT_TRUE(out.empty());
  // A tetrahedron (full-dimensional) gives its four facets.
  detail::hull_boundary_facets<Kernel>(3, {0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 0, 2}, 4, {0, 0, 0, 0}, out);
  EXPECT_EQ(out.size(), 12u);
}

TEST(TableGeneration, FlatHullIsALogicErrorNotAnEmptyEntry) {
  expect_flat_hull_throws<HullFilteredExactKernel>();
  expect_flat_hull_throws<HullExactKernel>();
  expect_flat_hull_throws<HullNaiveDoubleKernel>();
}

TEST(TableGeneration, AllInsideIntervalCubeIsTheCube) {
  // Every vertex inside: the entry triangulates the whole cube; positive determinants summing
  // to 3! * 2^3 = 48.
  const Polytope c = make_cube(3);
  std::uint64_t code = 0;
  for (int v = 0; v < 8; ++v) code = code * 3 + 1;
  const TableEntry e = generate_entry<HullFilteredExactKernel>(c, TableType::interval, code);
  auto pos = iso_vertex_midpoints(c, TableType::interval);
  long long total = 0;
  for (std::size_t s = 0; s < e.simplex_count(); ++s) {
    std::vector<std::vector<long long>> m;
    for (int i = 1; i <= 3; ++i) {
      std::vector<long long> r;
      for (int j = 0; j < 3; ++j)
        r.push_back(pos[e.vertices[s * 4 + i]][j] - pos[e.vertices[s * 4]][j]);
      m.push_back(r);
    }
    const long long d = det_int(m);
    EXPECT_GT(d, 0);
    total += d;
  }
  EXPECT_EQ(total, 48);
  for (auto v : e.vertices) EXPECT_GE(v, 2 * c.edge_count());  // only vertex iso-vertices
}

TEST(TableGeneration, WholeTableBitIdenticalAtAnyThreadCount) {
  const Polytope c = make_cube(3);
  LookupTable one, two;
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 1);
    one = generate_table(c, TableType::interval);
  }
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 2);
    two = generate_table(c, TableType::interval);
  }
  ASSERT_EQ(one.entries.size(), 6561u);
  EXPECT_EQ(one.entries, two.entries);
  EXPECT_EQ(table_checksum(one), table_checksum(two));
}

TEST(TableGeneration, FactoryGivesWholeAndLazyTables) {
  auto whole = make_interval_table(make_cube(3));
  EXPECT_NE(dynamic_cast<PrecomputedIntervalTable*>(whole.get()), nullptr);
  auto lazy = make_interval_table(make_cube(4));
  ASSERT_NE(dynamic_cast<LazyIntervalTable*>(lazy.get()), nullptr);
  const std::uint64_t code = 12345678;
  auto a = lazy->entry(code);
  auto b = lazy->entry(code);
  EXPECT_EQ(a, b);
  EXPECT_EQ(*a, generate_entry<HullFilteredExactKernel>(make_cube(4), TableType::interval, code));
  const TableStats s = lazy->stats();
  EXPECT_EQ(s.lookups, 2u);
  EXPECT_EQ(s.hits, 1u);
  EXPECT_EQ(s.misses, 1u);
  EXPECT_EQ(s.entries, 1u);
  EXPECT_GT(s.bytes, 0u);
}

}  // namespace
}  // namespace tviv
