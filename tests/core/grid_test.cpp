#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "tviv/core/error.hpp"
#include "tviv/core/grid.hpp"

namespace tviv {
namespace {

TEST(Grid, HexahedronVertexOrderFollowsTableBits) {
  RegularGrid g;
  g.dims = {4, 3, 5};
  g.origin = {1, 2, 3};
  g.spacing = {0.5, 2, 1};
  const Grid grid = g;
  EXPECT_EQ(node_count(grid), 60);
  EXPECT_EQ(cell_count(grid), 3 * 2 * 4);
  std::array<std::int64_t, 8> nodes;
  const std::int64_t cell = 1 + 3 * (1 + 2 * 2);  // cell (1, 1, 2)
  cell_nodes(grid, cell, nodes);
  for (int v = 0; v < 8; ++v) {
    const Vec3 p = node_position(grid, nodes[v]);
    EXPECT_DOUBLE_EQ(p[0], 1 + 0.5 * (1 + (v & 1))) << v;
    EXPECT_DOUBLE_EQ(p[1], 2 + 2.0 * (1 + ((v >> 1) & 1))) << v;
    EXPECT_DOUBLE_EQ(p[2], 3 + 1.0 * (2 + ((v >> 2) & 1))) << v;
  }
}

TEST(Grid, CurvilinearCellsUseTheirOwnPoints) {
  CurvilinearGrid g;
  g.dims = {2, 2, 2};
  for (int v = 0; v < 8; ++v) g.points.push_back({double(v), double(v * v), -double(v)});
  const Grid grid = g;
  ASSERT_EQ(cell_count(grid), 1);
  std::array<std::int64_t, 8> nodes;
  cell_nodes(grid, 0, nodes);
  for (int v = 0; v < 8; ++v) EXPECT_EQ(nodes[v], v);
  const auto b = grid_bounds(grid);
  EXPECT_EQ(b[0][2], -7);
  EXPECT_EQ(b[1][1], 49);
}

TEST(Grid, TetrahedralCellsAndBadIndices) {
  TetrahedralGrid t;
  t.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  t.tets = {{0, 1, 2, 3}};
  Grid grid = t;
  EXPECT_EQ(cell_kind(grid), CellKind::Tetrahedron);
  EXPECT_NO_THROW(check_grid(grid, "mesh.vtu"));
  std::get<TetrahedralGrid>(grid).tets[0][2] = 4;
  try {
    check_grid(grid, "mesh.vtu");
    FAIL() << "out-of-range index accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "mesh.vtu");
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
}

TEST(Grid, DimensionProductOverflowIsAnInputError) {
  const Index3 huge{std::int64_t{1} << 40, std::int64_t{1} << 40, 4};
  EXPECT_THROW(checked_node_count(huge, "big.vti"), InputError);
  EXPECT_THROW(checked_node_count({0, 4, 4}, "zero.vti"), InputError);
  EXPECT_EQ(checked_node_count({3, 4, 5}, "ok.vti"), 60);
}

TEST(Grid, NonFiniteCoordinatesRejected) {
  CurvilinearGrid g;
  g.dims = {2, 1, 1};
  g.points = {{0, 0, 0}, {NAN, 0, 0}};
  EXPECT_THROW(check_grid(Grid(g), "nan.vts"), InputError);
}

}  // namespace
}  // namespace tviv
