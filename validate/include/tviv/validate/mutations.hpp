#pragma once
// Deliberately broken interval volumes, for showing that a validator can fail (a validator that
// never fails is not trusted): the consistency tests and notebook 05's gallery use them.
#include <cstdint>
#include <optional>

#include "tviv/core/time_series.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/interval_table.hpp"

namespace tviv {

struct RetriangulatedCell {
  SimplexMesh4 mesh;      // the volume with that cell's simplices replaced
  std::int64_t cell = -1;  // spatial cell index in the regular grid
};

// One interior cell of a regular grid's extracted volume (steps 0 and 1 of `series`, the 4-cube
// `table`) re-triangulated by the table entry of its x-mirrored case, mapped back: the same
// points and the same region, but its faces triangulated with another vertex order, which is
// what a table built without lexicographic insertion would do. Only cells whose outer 3-faces
// come out differently count (the others would be a no-op). The first such cell in index order,
// or nothing if the volume has none (a linear field, say).
std::optional<RetriangulatedCell> retriangulate_cell_mirrored(const SimplexMesh4& mesh,
                                                              const TimeSeries& series,
                                                              double alpha, double beta,
                                                              const IntervalTable& table);

}  // namespace tviv
