#pragma once
// Fixtures shared by the extraction and validation tests: the interval tables (generated once
// per test program), a unit box grid and a time series sampled from a formula.
#include <cmath>
#include <cstdint>
#include <vector>

#include "tviv/core/grid.hpp"
#include "tviv/core/time_series.hpp"
#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/interval_table.hpp"

namespace tviv::test {

inline const IntervalTable& cube4_table() {
  static const auto table = make_interval_table(make_cube(4));
  return *table;
}
inline const IntervalTable& cube3_table() {
  static const auto table = make_interval_table(make_cube(3));
  return *table;
}
inline const IntervalTable& prism_table() {
  static const auto table = make_interval_table(make_prism(make_simplex(3)));
  return *table;
}
inline const IntervalTable& tet3_table() {
  static const auto table = make_interval_table(make_simplex(3));
  return *table;
}

// An n x n x n grid spanning [0, size]^3.
inline RegularGrid box(std::int64_t n, double size = 1.0) {
  RegularGrid g;
  g.dims = {n, n, n};
  const double h = size / double(n - 1);
  g.spacing = {h, h, h};
  return g;
}

// The n^3 box of box(n, size), smoothly warped (cells are not parallelepipeds) and multiplied
// by `mirror` in x (-1: a left-handed grid).
inline CurvilinearGrid warped_box(std::int64_t n, double size, double mirror = 1.0) {
  const RegularGrid r = box(n, size);
  CurvilinearGrid c;
  c.dims = r.dims;
  for (std::int64_t i = 0; i < node_count(r); ++i) {
    const Vec3 p = node_position(r, i);
    c.points.push_back({mirror * (p[0] + 0.05 * std::sin(3 * p[1])), p[1] + 0.04 * p[0] * p[2],
                        p[2] + 0.03 * std::cos(4 * p[0])});
  }
  return c;
}

// The cubes of box(n, size), each split into 6 tetrahedra along its main diagonal (Kuhn).
inline TetrahedralGrid kuhn_box(std::int64_t n, double size) {
  const RegularGrid r = box(n, size);
  TetrahedralGrid tg;
  for (std::int64_t i = 0; i < node_count(r); ++i) tg.points.push_back(node_position(r, i));
  const Index3 d = r.dims;
  const int perms[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
  for (std::int64_t k = 0; k + 1 < d[2]; ++k)
    for (std::int64_t j = 0; j + 1 < d[1]; ++j)
      for (std::int64_t i = 0; i + 1 < d[0]; ++i) {
        auto node = [&](int bits) {
          return structured_node(d, i + (bits & 1), j + (bits >> 1 & 1), k + (bits >> 2 & 1));
        };
        for (const auto& p : perms) {
          const int a = p[0], b = a | p[1], c = b | p[2];
          tg.tets.push_back({node(0), node(a), node(b), node(c)});
        }
      }
  return tg;
}

// The series whose step k at `times[k]` samples f(position, time) at every node.
template <class F>
TimeSeries series_of(const Grid& grid, const std::vector<double>& times, F f) {
  std::vector<std::vector<double>> fields;
  for (double t : times) {
    std::vector<double> v(static_cast<std::size_t>(node_count(grid)));
    for (std::int64_t i = 0; i < node_count(grid); ++i)
      v[static_cast<std::size_t>(i)] = f(node_position(grid, i), t);
    fields.push_back(std::move(v));
  }
  return make_in_memory_series(grid, times, std::move(fields), "test");
}

// How many of each simplex's five 3-faces another simplex of the mesh shares (5: interior).
inline std::vector<int> shared_facet_counts(const SimplexMesh4& m) {
  const auto facets = sorted_facets(m);
  std::vector<int> shared(m.simplices.size(), 0);
  for (std::size_t i = 0; i + 1 < facets.size(); ++i)
    if (facets[i].v == facets[i + 1].v) {
      ++shared[facets[i].simplex];
      ++shared[facets[i + 1].simplex];
    }
  return shared;
}

// The first simplex whose five vertices are grid nodes with value `alpha` and whose facets are
// all shared (it lies inside a plateau at alpha), or -1.
inline std::int64_t simplex_inside_plateau(const SimplexMesh4& m, double alpha) {
  const std::vector<int> shared = shared_facet_counts(m);
  for (std::size_t s = 0; s < m.simplices.size(); ++s) {
    bool plateau = shared[s] == 5;
    for (auto v : m.simplices[s]) plateau = plateau && m.keys[v].is_node() && m.values[v] == alpha;
    if (plateau) return static_cast<std::int64_t>(s);
  }
  return -1;
}

}  // namespace tviv::test
