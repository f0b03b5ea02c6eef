#pragma once
// Series on every grid kind for the spatial-block tests (geometry and validate): small enough
// that a test program runs every block split on all of them in well under 3 s.
#include <cmath>
#include <string>
#include <vector>

#include "tviv/core/grid.hpp"
#include "tviv/core/time_series.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "volume_fixtures.hpp"

namespace tviv::test {

struct BlockCase {
  std::string name;
  TimeSeries series;
  double alpha, beta;
};

inline double block_field(const Vec3& p, double t) {
  return std::sin(5 * p[0] + 2 * t) + std::cos(4 * p[1] - t) * p[2];
}

inline std::vector<BlockCase> make_block_cases() {
  const std::vector<double> times{0.0, 0.3, 0.7};
  std::vector<BlockCase> c;
  c.push_back({"regular", series_of(box(9, 1.0), times, block_field), -0.2, 0.5});
  // 9 x 7 x 6 nodes: axes of different lengths, so the split rule's axis choice matters.
  RegularGrid slab = box(9, 1.0);
  slab.dims = {9, 7, 6};
  c.push_back({"regular-slab", series_of(slab, times, block_field), -0.2, 0.5});
  c.push_back({"curvilinear", series_of(warped_box(8, 1.0), times, block_field), -0.2, 0.5});
  c.push_back(
      {"curvilinear-mirrored", series_of(warped_box(8, 1.0, -1.0), times, block_field), -0.2, 0.5});
  c.push_back({"tetrahedral", series_of(kuhn_box(6, 1.0), times, block_field), -0.2, 0.5});
  return c;
}

inline const std::vector<BlockCase>& block_cases() {
  static const std::vector<BlockCase> c = make_block_cases();  // once per test program
  return c;
}

// The grid's tables, made once per cell kind and test program (the lazily filled 4-cube table
// would otherwise recompute its entries in every test).
inline const GridTables& block_tables(const Grid& grid) {
  if (cell_kind(grid) == CellKind::Hexahedron) {
    static const GridTables hexahedra = make_grid_tables(Grid{box(2, 1.0)});
    return hexahedra;
  }
  static const GridTables tetrahedra = make_grid_tables(Grid{kuhn_box(2, 1.0)});
  return tetrahedra;
}

}  // namespace tviv::test
