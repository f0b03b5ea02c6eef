#pragma once
// Thickness validators for projected 4-simplices (DESIGN.md section 3). Each returns a report
// with the worst offender; a report passes when every checked item's error is within its
// rounding bound (worst_ratio <= 1). The bounds are first-order rounding models (see the .cpp),
// so a real error (a wrong or missing tetrahedron, a Table 1 decomposition) is orders of
// magnitude above them.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tviv/core/meshes.hpp"
#include "tviv/core/time_series.hpp"
#include "tviv/geometry/project.hpp"
#include "tviv/validate/check_report.hpp"

namespace tviv {

// A thickness check's report (check_report.hpp). name: "simplex-volume", "fibre",
// "thick-vertex", "constant-thickness", "linear-thickness", "finite", "point-times". checked
// counts simplices, sample points, cells or points; failures those whose error exceeds their
// bound; skipped_items those that could not be checked (reason in the .cpp); worst_value is the
// worst item's |error| and worst_index its simplex, sample, cell or point (worst_kind says which).
using ThicknessReport = CheckReport;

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

// Where the thick vertex R of each 4-simplex is (the check the integrals cannot make: Table 2's
// tets are a cone from R over the shadow's closed boundary, so check_simplex_volumes passes
// wherever R is). Per simplex with tetrahedra: its tets share exactly one thick vertex (a point
// after the projected input points, project.hpp's layout), every other vertex carries dt = 0,
// and the tets' class is the one the exact signs of lambda give. Classes 1 and 2 (R strictly
// inside the shadow): the dt at R equals the signed length of the simplex's fibre through R (the
// line through R along the direction clipped against the 4-simplex in 4D, as the fibre check
// clips), which is zero unless R lies in the shadow. Classes 3(a), 3(b), 4 and 5 (R on the
// shadow's boundary, where a clip in double cannot decide): R and dt against the exact Radon
// point R* (the unique point of the shadow with the longest fibre) and that fibre's signed length
// dt*, in exact arithmetic: R must be R*'s vertex bit for bit in 3(b), 4 and 5, within the
// double construction's stated rounding of R* in 3(a), and dt within its stated rounding of dt*.
// skipped_items counts simplices whose bound is not finite (volume or weights below rounding).
// Table 1 (no R, dt = 1 everywhere) fails it.
ThicknessReport check_thick_vertices(const SimplexMesh4& mesh, const ThickTetMesh& tets,
                                     const ProjectionFrame& frame);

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
// The same for one step pair (values v0 at step `step`, v1 at step + 1), appended to `out`:
// what a streamed projection checks pair by pair.
void append_fully_inside_cells(const Grid& grid, std::span<const double> v0,
                               std::span<const double> v1, std::size_t step, double thickness,
                               double alpha, double beta, std::vector<ConstantCell>& out);

// In every listed cell, at `samples_per_cell` random points of the cell's tetrahedra, the summed
// dt of the cell's tetrahedra equals the cell's thickness (the paper's constant plate).
// Table 1 fails it.
ThicknessReport check_constant_thickness(const SimplexMesh4& mesh, const ThickTetMesh& tets,
                                         std::span<const ConstantCell> cells,
                                         int samples_per_cell = 8, std::uint64_t seed = 1);

// A field linear in (x, y, z, t): f = gradient . (x, y, z, t) + offset, with the interval
// [alpha, beta], the series' times and the grid's cell count (to read simplex_cell).
struct LinearField {
  std::array<double, 4> gradient{0, 0, 0, 0};
  double offset = 0.0;
  double alpha = 0.0, beta = 0.0;
  std::vector<double> times;
  std::uint64_t cell_count = 0;
};

// Length of {t in [t0, t1] : alpha <= f(p, t) <= beta} (closed form).
double linear_fibre_length(const LinearField& field, const std::array<double, 3>& p, double t0,
                           double t1);

// Projection along t of a linear field's volume: the PL interpolation reproduces the field, so in
// every space-time cell with tetrahedra (crossed or inside; many table entries, not only the
// all-inside one), at `samples_per_cell` random points p of the cell's tetrahedra, the summed dt
// of the cell's tetrahedra equals linear_fibre_length(p, t_k, t_k+1). Table 1 fails it, and so
// does a tetrahedron dropped in a partly inside cell (which check_constant_thickness never sees).
ThicknessReport check_linear_thickness(const SimplexMesh4& mesh, const ThickTetMesh& tets,
                                       const LinearField& field, int samples_per_cell = 8,
                                       std::uint64_t seed = 1);

// Every coordinate, t and dt finite; every tet index in range.
ThicknessReport check_finite(const ThickTetMesh& tets);

// The time carried by the projected input points: t at point i (i below the 4D point count;
// decompose_simplices puts them first) equals the 4D point's time coordinate, bit for bit (it
// is copied, whatever the direction). A projection with fewer points than the 4D volume fails.
// worst: the point with the largest |difference| (worst_kind "point").
ThicknessReport check_point_times(const SimplexMesh4& mesh, const ThickTetMesh& tets);

}  // namespace tviv
