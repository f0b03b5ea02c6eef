#pragma once
// Thickness validators for projected 4-simplices (DESIGN.md section 3). Each returns a report
// with the worst offender; a report passes when every checked item's error is within its
// rounding bound (worst_ratio <= 1). The bounds are first-order rounding models (see the .cpp),
// so a real error (a wrong or missing tetrahedron, a Table 1 decomposition) is orders of
// magnitude above them.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tviv/core/meshes.hpp"
#include "tviv/core/time_series.hpp"
#include "tviv/geometry/project.hpp"

namespace tviv {

struct ThicknessReport {
  std::string check;            // "simplex-volume", "fibre", "constant-thickness", "finite"
  bool passed = true;
  std::uint64_t checked = 0;    // simplices, sample points or cells checked
  std::uint64_t failures = 0;   // items whose error exceeds their bound
  std::uint64_t skipped = 0;    // items that could not be checked (reason in the .cpp)
  double worst_ratio = 0.0;     // max over items of |error| / bound
  double worst_error = 0.0;     // |error| of that item
  double max_relative_error = 0.0;  // max |error| / |expected| over items with expected != 0
  std::uint64_t worst_index = 0;    // simplex, sample or cell of the worst offender
  std::string worst_detail;
};

// Per 4-simplex: sum over its tetrahedra (tet_source) of signed volume x mean vertex dt equals
// its signed 4-volume (det / 24 in the original coordinates).
ThicknessReport check_simplex_volumes(const SimplexMesh4& mesh, const ThickTetMesh& tets,
                                      const ProjectionFrame& frame);

// At `samples` random points of the shadow (uniform in the tetrahedra's volume), the summed
// interpolated dt equals the signed length of the line through the point along the direction
// inside the 4-simplices, computed by clipping the line against each 4-simplex in 4D.
ThicknessReport check_fibre_identity(const SimplexMesh4& mesh, const ThickTetMesh& tets,
                                     const ProjectionFrame& frame, int samples = 2000,
                                     std::uint64_t seed = 1);

// A space-time cell whose values lie inside the interval at both steps, and the fibre length
// every point of its shadow must have (t_k+1 - t_k along t).
struct ConstantCell {
  std::uint64_t cell = 0;  // as in SimplexMesh4::simplex_cell
  double thickness = 0.0;
};

// Cells whose space-time vertices (16 for a hexahedron x time, 8 for a prism) all have interval
// digit 1 (alpha <= f < beta, the tables' convention) at both steps, numbered as extraction
// numbers them (spatial cell + step * cell count), with thickness t_k+1 - t_k.
std::vector<ConstantCell> fully_inside_cells(const TimeSeries& series, double alpha, double beta);

// In every listed cell, at `samples_per_cell` random points of the cell's tetrahedra, the summed
// dt of the cell's tetrahedra equals the cell's thickness (the paper's constant plate).
// Table 1 fails it.
ThicknessReport check_constant_thickness(const SimplexMesh4& mesh, const ThickTetMesh& tets,
                                         std::span<const ConstantCell> cells,
                                         int samples_per_cell = 8, std::uint64_t seed = 1);

// Every coordinate, t and dt finite; every tet index in range.
ThicknessReport check_finite(const ThickTetMesh& tets);

}  // namespace tviv
