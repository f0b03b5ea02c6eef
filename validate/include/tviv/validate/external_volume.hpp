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
// merged by exact coordinates. A tetrahedron left with a repeated vertex by that merge
// ("collapsed": VTK's clip writes a crossing at a node whose value is exactly the isovalue as a
// point of its own at the node's coordinates) has zero volume and a boundary that cancels (its
// two faces on the same three vertices have opposite orientations, the others are not
// triangles): it is counted and left out of the facet check. On a regular data grid a vertex is
// located by cell index and the grid's boundary is its six planes (exact comparisons); on a
// curvilinear or tetrahedral grid each vertex is recognised as a node, a point of a grid edge or
// a point inside a cell (validate/src/external_volume_cells.hpp states the rounding bounds of
// that recognition) and a triangle is on the grid's boundary when the nodes of its vertices'
// sites belong to one boundary face (combinatorial). Vertices outside the grid (its bounds, or
// every cell of a curvilinear or tetrahedral grid) are an InputError.
//   orientations  every tetrahedron positive (det(p1 - p0, p2 - p0, p3 - p0) > 0, CGAL's exact
//                 orient3d). An inverted one is tested again with every vertex on a grid edge
//                 moved to the edge's middle (where the cell table put it): inverted there too
//                 fails (a flipped tetrahedron); positive there it is "inverted by
//                 interpolation" (a fold the data makes), counted like zero-volume ones.
//   facets        every triangle used once or twice, twice with opposite orientation; once
//                 only on f = alpha or f = beta (all three vertices' interpolated values within
//                 their value tolerance of the isovalue) or on the grid's boundary (above).
//   values        the data, interpolated at each vertex (trilinear in a hexahedron, linear on
//                 an edge or in a tetrahedron), within
//                 [alpha - tol, beta + tol] (tol: value_tolerance()).
//   volume        total signed volume against extract_interval_volume_3d of the data at that
//                 step (3-cube table, or the tetrahedron's on a tetrahedral grid), within the
//                 rounding of the coordinates times the boundary's area plus both sums'
//                 rounding (and options.volume_relative_tolerance, for another cell table).
// Tolerances follow from the precision the points were stored in (coordinate_precision below).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tviv/core/grid.hpp"
#include "tviv/core/meshes.hpp"
#include "tviv/core/time_series.hpp"
#include "tviv/geometry/extract_io.hpp"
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

// The same, a piece of the volume at a time: add() takes points [first_point, first_point + n)
// (mesh.points, keys, values) and simplices in global indices starting at first_simplex (to name
// a simplex with an offending vertex), and returns each point's distance from extraction's
// position (0 where bitwise or moved beyond tolerance). Pieces in order give check_vertex_keys4's
// result. The steps' values are loaded as the keys ask for them, at most three held.
class VertexKeyChecker {
 public:
  VertexKeyChecker(const TimeSeries& series, double alpha, double beta, const std::string& source);
  ~VertexKeyChecker();
  std::vector<double> add(const SimplexMesh4& piece, std::uint64_t first_point,
                          std::uint64_t first_simplex);
  KeyChecks finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A .tv4 file checked pair by pair (streamed): memory holds one step pair of the volume, the
// previous pair's points and three steps of the data, whatever the number of steps. The report
// is validate_external_volume4's on the whole file (same checks, counts, worst offenders; the
// facet and orientation checks are StreamingConsistency's exhaustive form, whose report is
// check_facets' and check_simplex_orientations'). The volume tolerance for positions within
// rounding is bounded pair by pair: the sum over pairs of 2 x (the pair's largest position
// deviation) x (the 3-volume of the pair's own boundary, its faces on the shared steps included),
// at least the whole volume's bound.
//
// Streaming needs the order tviv writes: simplices grouped by step pair in ascending order (the
// pair from simplex_cell / cell_count), each pair's vertex keys on its two steps, and each pair's
// simplices naming its own points (those after every point the earlier pairs name) or the
// previous pair's points on their shared step. A file in another order is read whole and
// checked by validate_external_volume4; `streamed` says which, `why_not` why.
struct ExternalVolumeFileReport {
  ConsistencyReport report;
  bool streamed = false;
  std::string why_not;
  std::uint64_t pairs = 0;
  std::uint64_t largest_pair_simplices = 0;  // the most simplices held at once
};
// `in` is `file` opened (its constructor has checked the file as a whole).
ExternalVolumeFileReport validate_external_volume4_file(SimplexMeshFileReader& in,
                                                        const std::string& file,
                                                        const TimeSeries& series, double alpha,
                                                        double beta,
                                                        const ExternalVolumeOptions& options = {});

// Rounding of a sum of n terms of absolute sum `abs_sum`, with its terms each computed to a few
// roundings: (n + 8) * 2^-53 * abs_sum (Higham's bound for recursive summation, plus the
// determinant's own roundings).
double summation_tolerance(std::uint64_t n, double abs_sum);

// |total - expected| <= tolerance passes; `what` names the reference.
ConsistencyCheck check_volume_against(const std::string& name, double total, double expected,
                                      double tolerance, const std::string& what);

// ---- 3D (.vtu / .vtk) ----

// The tetrahedra as read (TetrahedralGrid: points and cells, VTK's vertex order) checked against
// one step's values on `grid`. Throws InputError (naming options.source) for a vertex outside
// the grid, or alpha > beta.
ConsistencyReport validate_external_volume3(const TetrahedralGrid& mesh, const Grid& grid,
                                            std::span<const double> values, double alpha,
                                            double beta, const ExternalVolumeOptions& options = {});

// The precision the coordinates were stored in: Float32 (roundoff 2^-24) when every coordinate
// is exactly a float; decimal text of d <= 15 significant digits (roundoff 5 * 10^-d, a half unit
// in the last digit relative to the number) when every coordinate reads back from its shortest
// decimal of at most d digits (a legacy ASCII .vtk prints its floats with 6); else Float64
// (2^-53).
struct CoordinatePrecision {
  double roundoff = 0x1p-53;
  std::string what = "Float64";
};
CoordinatePrecision coordinate_precision(std::span<const Vec3> points);
double coordinate_roundoff(std::span<const Vec3> points);

}  // namespace tviv
