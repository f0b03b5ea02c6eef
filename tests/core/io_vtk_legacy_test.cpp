// VTK legacy reader against files VTK 9 wrote (ASCII and BINARY, file versions 5.1 and 4.2)
// and VTK's own tetraMesh.vtk.
#include <gtest/gtest.h>

#include "io_fixtures.hpp"
#include "test_support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"

namespace tviv::test {
namespace {

TEST(LegacyRead, StructuredPointsAsciiAndBinary) {
  for (const char* name : {"legacy_points_ascii.vtk", "legacy_points_binary.vtk"}) {
    SCOPED_TRACE(name);
    const Dataset d = read_dataset(fixture(name).string());
    expect_fixture_grid(d.grid);
    expect_array(d, "f32", f_formula);  // SCALARS with LOOKUP_TABLE default
    expect_array(d, "f64", f_formula);  // FIELD arrays
    for (const char* a : {"u8", "u16", "u32", "u64"}) expect_array(d, a, g_formula);
    for (const char* a : {"i8", "i16", "i32", "i64"}) expect_array(d, a, g_formula, -10.0);
    const DataArray* vec = d.find_point_array("vec");  // VECTORS
    ASSERT_NE(vec, nullptr);
    ASSERT_EQ(vec->components, 3);
    for (std::int64_t n = 0; n < 24; ++n) EXPECT_EQ(vec->values[3 * n + 1], 2 * f_formula(n));
    ASSERT_EQ(d.cell_arrays.size(), 1u);
    for (std::size_t c = 0; c < 6; ++c) EXPECT_EQ(d.cell_arrays[0].values[c], double(c));
    EXPECT_TRUE(d.has_time);
    EXPECT_EQ(d.time, 2.5);
  }
}

TEST(LegacyRead, StructuredGridAsciiAndBinary) {
  for (const char* name : {"legacy_sgrid_ascii.vtk", "legacy_sgrid_binary.vtk"}) {
    SCOPED_TRACE(name);
    const Dataset d = read_dataset(fixture(name).string());
    const auto* g = std::get_if<CurvilinearGrid>(&d.grid);
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(g->dims, (Index3{3, 3, 2}));
    // VTK's ASCII writer prints a limited number of digits; 1e-12 covers it for values < 4.
    const double tol = std::string(name).find("ascii") != std::string::npos ? 1e-12 : 0.0;
    for (std::int64_t n = 0; n < 18; ++n) {
      const double i = double(n % 3), j = double((n / 3) % 3), k = double(n / 9);
      EXPECT_NEAR(g->points[n][0], i + 0.1 * j, tol);
      EXPECT_NEAR(g->points[n][1], j + 0.05 * k * k, tol);
      EXPECT_NEAR(g->points[n][2], 1.5 * k + 0.01 * i, tol);
      EXPECT_EQ(d.find_point_array("f")->values[n], i + 10 * j + 100 * k + 0.25);
    }
    EXPECT_EQ(d.time, 1.0);
  }
}

TEST(LegacyRead, UnstructuredGridBothCellLayouts) {
  const std::array<std::array<std::int64_t, 4>, 5> tets{
      {{0, 1, 2, 4}, {3, 1, 2, 7}, {5, 1, 4, 7}, {6, 2, 4, 7}, {1, 2, 4, 7}}};
  for (const char* name : {"legacy_ugrid_ascii.vtk", "legacy_ugrid_binary.vtk",
                           "legacy_ugrid_ascii_v42.vtk", "legacy_ugrid_binary_v42.vtk"}) {
    SCOPED_TRACE(name);
    const Dataset d = read_dataset(fixture(name).string());
    const auto* t = std::get_if<TetrahedralGrid>(&d.grid);
    ASSERT_NE(t, nullptr);
    ASSERT_EQ(t->tets.size(), 5u);
    for (std::size_t c = 0; c < 5; ++c) EXPECT_EQ(t->tets[c], tets[c]);
    for (std::size_t n = 0; n < 8; ++n)
      EXPECT_EQ(d.find_point_array("f")->values[n],
                double(n & 1) + 2.0 * ((n >> 1) & 1) + 3.0 * (n >> 2));
    ASSERT_EQ(d.cell_arrays.size(), 1u);
    for (std::size_t c = 0; c < 5; ++c) EXPECT_EQ(d.cell_arrays[0].values[c], double(c));
  }
}

TEST(LegacyRealData, TetraMeshLoadsWithItsTetrahedra) {
  TVIV_REQUIRE_DATA("tetra/tetraMesh.vtk");
  const Dataset d = read_dataset(data_file("tetra/tetraMesh.vtk").string());
  const auto* t = std::get_if<TetrahedralGrid>(&d.grid);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->points.size(), 55u);  // "POINTS 55 float"
  ASSERT_EQ(t->tets.size(), 160u);   // "CELLS 160 800", all type 10
  EXPECT_EQ(t->tets[0], (std::array<std::int64_t, 4>{54, 32, 26, 7}));  // first CELLS line
  const std::vector<double> v = select_scalar(d, "scalars", "tetraMesh");
  EXPECT_EQ(v.size(), 55u);
  EXPECT_EQ(v[0], 4.0);  // first value after LOOKUP_TABLE my_table
  EXPECT_TRUE(d.warnings.empty());
}

}  // namespace
}  // namespace tviv::test
