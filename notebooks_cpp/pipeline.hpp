#pragma once
// The extraction step every notebook runs: the right interval table for the grid (4-cube for
// hexahedra, tetrahedron x time prism for tetrahedra), a cold cache, default options.
#include "tviv/core/time_series.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/polytope.hpp"

namespace tviv::notebook {

inline SimplexMesh4 extract(const TimeSeries& series, double alpha, double beta,
                            ExtractStats* stats = nullptr) {
  const bool tetrahedral = grid_kind(series.grid()) == GridKind::Tetrahedral;
  const auto table = make_interval_table(tetrahedral ? make_prism(make_simplex(3)) : make_cube(4));
  ExtractTables tables;
  (tetrahedral ? tables.prism : tables.cube4) = table.get();
  ExtractOptions o;
  o.alpha = alpha;
  o.beta = beta;
  return extract_interval_volume(series, tables, o, stats);
}

}  // namespace tviv::notebook
