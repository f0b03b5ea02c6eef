#pragma once
// The reader fixtures (tests/data/io, written by VTK, gfortran, teem and numpy through
// tests/data/io/make_fixtures.py) and the formulas they were written from, restated here.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "tviv/core/dataset.hpp"
#include "tviv/core/grid.hpp"

namespace tviv::test {

// TVIV_SOURCE_DIR is always set (tests/support/test_environment.cpp).
inline std::filesystem::path fixture(const std::string& name) {
  return std::filesystem::path(std::getenv("TVIV_SOURCE_DIR")) / "tests" / "data" / "io" / name;
}

// Regular fixture grid: dims (4, 3, 2), origin (0.5, -1, 2), spacing (0.5, 0.25, 2).
inline const Index3 kDims{4, 3, 2};
inline std::int64_t fi(std::int64_t n) { return n % 4; }
inline std::int64_t fj(std::int64_t n) { return (n / 4) % 3; }
inline std::int64_t fk(std::int64_t n) { return n / 12; }
inline double f_formula(std::int64_t n) { return fi(n) + 10.0 * fj(n) + 100.0 * fk(n) + 0.25; }
inline double g_formula(std::int64_t n) { return double(fi(n) + 4 * fj(n) + 12 * fk(n)); }

inline void expect_fixture_grid(const Grid& grid) {
  const auto* g = std::get_if<RegularGrid>(&grid);
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->dims, kDims);
  EXPECT_EQ(g->origin, (Vec3{0.5, -1, 2}));
  EXPECT_EQ(g->spacing, (Vec3{0.5, 0.25, 2}));
}

// Checks array `name` of `data` equals formula(node) (+ offset) exactly at every node.
template <class Formula>
void expect_array(const Dataset& data, const std::string& name, Formula formula,
                  double offset = 0.0) {
  const DataArray* a = data.find_point_array(name);
  ASSERT_NE(a, nullptr) << "no array " << name;
  ASSERT_EQ(a->components, 1);
  ASSERT_EQ(a->values.size(), static_cast<std::size_t>(node_count(data.grid)));
  for (std::size_t n = 0; n < a->values.size(); ++n)
    ASSERT_EQ(a->values[n], formula(static_cast<std::int64_t>(n)) + offset)
        << name << " at node " << n;
}

}  // namespace tviv::test
