#pragma once
// Checks for interval volumes tviv did not make: a volume file and the data it claims to come
// from. Each check returns a ConsistencyCheck (consistency.hpp) naming its first offender (the
// lowest simplex, tetrahedron or vertex index, with coordinates); a report gathers them.
//
// 4D (.tv4: 4-simplices whose vertices carry VertexKeys, meshes.hpp). The keys name space-time
// nodes of the series (node n at step k = n + k * node_count), so the data is the series the
// volume was extracted from, steps 0..step_count-1. A key naming a node outside it is a
// mismatch between volume and data: InputError (bad input, exit 2), not a failed check.
//   facets        check_facets with the BoundaryClassifier of the data (consistency.hpp)
//   orientations  check_simplex_orientations (exact)
//   values        every crossing key is a space-time grid edge whose end values straddle its
//                 isovalue ((fa < iso) != (fb < iso), the extraction's digit rule, exact) and
//                 carries value alpha or beta; every node key is a node with alpha <= f <= beta
//                 and carries f. Decided on the data's values, without tolerance.
//   positions     each vertex lies where its key says: the node, or the point of the edge at
//                 parameter (iso - fa) / (fb - fa) from the lower node, computed as extraction
//                 does. Bitwise equal positions pass exactly (a moved vertex is caught however
//                 small the move); others pass within kPositionUlps units of rounding of the
//                 coordinates involved (another program's interpolation formula) and are
//                 counted; beyond that the vertex is named.
//   volume        total signed 4-volume against the closed form (when the caller knows one) and
//                 against tviv's own extraction of the same data, within
//                 summation_tolerance() plus, when positions are not bitwise, the largest
//                 position deviation times the boundary's 3-volume.
//
// 3D (a tetrahedral .vtu / .vtk: the interval volume alpha <= f <= beta of one time step, as
// VTK's clip filters or ParaView's Iso Volume + Tetrahedralize write it). No keys: vertices are
// merged by exact coordinates. The data's grid must be regular (point location by cell index;
// other grids are an InputError); vertices outside the grid's bounds are an InputError.
//   orientations  every tetrahedron positive (det(p1 - p0, p2 - p0, p3 - p0) > 0, CGAL's exact
//                 orient3d). An inverted one is tested again with every vertex on a grid edge
//                 moved to the edge's middle (where the cell table put it): inverted there too
//                 fails (a flipped tetrahedron); positive there it is "inverted by
//                 interpolation" (a fold the data makes), counted like zero-volume ones.
//   facets        every triangle used once or twice, twice with opposite orientation; once
//                 only on f = alpha or f = beta (all three vertices' interpolated values within
//                 their value tolerance of the isovalue) or on one of the grid's six bounding
//                 planes (all three vertices on it, exact comparison).
//   values        the data, trilinearly interpolated at each vertex, within
//                 [alpha - tol, beta + tol] (tol: value_tolerance()).
//   volume        total signed volume against extract_interval_volume_3d of the data at that
//                 step (3-cube table), within volume_tolerance3().
// Tolerances follow from the precision the points were stored in: Float32 (VTK's default for
// float data) when every coordinate is exactly a float, else Float64.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tviv/core/grid.hpp"
#include "tviv/core/meshes.hpp"
#include "tviv/core/time_series.hpp"
#include "tviv/validate/consistency.hpp"

namespace tviv {

// Positions of another program's interpolation may differ from extraction's by a few roundings
// (s computed from the other end, fma, ...): each coordinate within kPositionUlps * 2^-53 *
// (|pa| + |pb|) of extraction's (a lerp has 3 roundings, each at most 2^-53 of those
// magnitudes; 16 leaves room for a different order of operations).
inline constexpr double kPositionUlps = 16.0;

struct ExternalVolumeOptions {
  std::string source;                     // the volume file, named in errors and reports
  std::optional<double> expected_volume;  // a closed form, when the field has one
  std::string expected_volume_what;
  bool compare_with_extraction = true;    // extract the same data with tviv and compare volumes
  // The table for that extraction: the 4-cube (or prism) table in 4D, the 3-cube table in 3D;
  // made when null.
  const IntervalTable* table = nullptr;
  // Added to the volume checks' rounding tolerance, relative to the reference's |volume|. 0 by
  // default: the same vertices joined by the same tables give the same volume to rounding. A
  // mesh from another cell table (VTK's clip tables cut a cell along other diagonals and
  // polygons through the same edge crossings) differs by O(h^2 |f''|) per crossed cell where f
  // is not linear: that is a real difference of the two piecewise-linear volumes, which the
  // caller can choose to accept here.
  double volume_relative_tolerance = 0.0;
};

// ---- 4D (.tv4) ----

// Every check above on a .tv4 against the series it came from. Throws InputError (naming
// options.source) when the keys do not fit the data.
ConsistencyReport validate_external_volume4(const SimplexMesh4& mesh, const TimeSeries& series,
                                            double alpha, double beta,
                                            const ExternalVolumeOptions& options = {});

// The values (keys) and positions checks alone (the series' steps are loaded as the keys need them).
struct KeyChecks {
  ConsistencyCheck keys, positions;
  double max_position_deviation = 0;  // largest |coordinate - extraction's|, 0 when bitwise
};
KeyChecks check_vertex_keys4(const SimplexMesh4& mesh, const TimeSeries& series, double alpha,
                             double beta, const std::string& source);

// Rounding of a sum of n terms of absolute sum `abs_sum`, with its terms each computed to a few
// roundings: (n + 8) * 2^-53 * abs_sum (Higham's bound for recursive summation, plus the
// determinant's own roundings).
double summation_tolerance(std::uint64_t n, double abs_sum);

// |total - expected| <= tolerance passes; `what` names the reference.
ConsistencyCheck check_volume_against(const std::string& name, double total, double expected,
                                      double tolerance, const std::string& what);

// ---- 3D (.vtu / .vtk) ----

// The tetrahedra as read (TetrahedralGrid: points and cells, VTK's vertex order) checked against
// one step's values on `grid`. Throws InputError (naming options.source) for a grid other than
// regular, a vertex outside the grid's bounds, or alpha > beta.
ConsistencyReport validate_external_volume3(const TetrahedralGrid& mesh, const Grid& grid,
                                            std::span<const double> values, double alpha,
                                            double beta, const ExternalVolumeOptions& options = {});

// Coordinates' unit roundoff: 2^-24 when every coordinate of `points` is exactly a float, else
// 2^-53.
double coordinate_roundoff(std::span<const Vec3> points);

}  // namespace tviv
