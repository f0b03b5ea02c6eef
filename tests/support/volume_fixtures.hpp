#pragma once
// Fixtures shared by the extraction and validation tests: the interval tables (generated once
// per test program), a unit box grid and a time series sampled from a formula.
#include <cstdint>
#include <vector>

#include "tviv/core/grid.hpp"
#include "tviv/core/time_series.hpp"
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

}  // namespace tviv::test
