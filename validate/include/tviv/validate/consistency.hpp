#pragma once
// Consistency of an extracted 4D interval volume (DESIGN.md section 2). Each check returns its
// counts and the worst offender (simplex and space-time cell); a report gathers them.
//
//  facets     every 3-face is used by one or two 4-simplices; two with opposite induced
//             orientation; one only on f = alpha, f = beta, the grid boundary or a time boundary
//             (decided from the vertices' keys, combinatorially). Two forms (FacetCheckForm):
//             the facet certificate against the table the volume claims to come from (the
//             default where that table and the step values are given; consistency_stream.hpp
//             says what it proves), or every facet sorted and counted (check_facets).
//  volumes    exact 4D orientation of every simplex (CGAL Epick_d predicate), at its real points
//             and at the table's own vertex positions (every node at its node, every crossing at
//             the midpoint of its space-time edge: an affine image of the table's integer
//             coordinates; index space (i, j, k, step) on structured grids times the grid's
//             handedness, the cell's own frame on tetrahedral grids times the tet's orientation).
//             Negative at the table positions is a wrong orientation and fails. Positive there
//             but negative at the real points is inverted by interpolation (or a folded
//             curvilinear cell): counted, not failed. The table's "vertical" simplices are flat at
//             the table positions (the table orients them by its lifted isosurface, which needs
//             the cell's digits): counted and judged at their real points only, so a flipped one
//             is left to the facet check. Zero at the real points fails unless the data forces it
//             (two coincident points, a crossing at parameter 0 or 1, i.e. at a grid node, four
//             or five vertices at one isovalue, or a flat tetrahedral cell); one node at alpha or
//             beta is no excuse by itself.
//  volume     the total signed 4-volume against a closed form (linear field: the slab in the
//             domain; a field inside the interval everywhere: the domain).
//  slice      the volume's 3-faces on a time step (slice_at_step: by keys) against the 3D
//             interval volume computed directly from the 3D interval table at that step: the same
//             tetrahedra, exactly (sets of key tuples with orientation) and at the same points.
//  tetgen     the surface boundaries at t1 and t2 checked for self-intersections with TetGen's
//             -d detection, run in a child process (TetGen can kill its process on bad input).
//  surfaces   the alpha and beta surfaces at t1 and t2 against the interval volume there (the
//             boundary pieces): the slice's boundary is the two surfaces plus triangles on the
//             grid's boundary (as oriented chains, by coordinates), and every surface point
//             has f = its isovalue.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tviv/core/grid.hpp"
#include "tviv/core/meshes.hpp"
#include "tviv/core/time_series.hpp"
#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "tviv/validate/check_report.hpp"

namespace tviv {

// A consistency check's report (check_report.hpp): worst_index is the worst offender's simplex
// (worst_kind "simplex"), worst_cell its space-time cell.
using ConsistencyCheck = CheckReport;

struct FacetCounts {
  std::uint64_t facets = 0;       // distinct 3-faces
  std::uint64_t interior = 0;     // used by two simplices
  std::uint64_t on_alpha = 0, on_beta = 0, on_grid = 0, on_time_start = 0, on_time_end = 0;
  std::uint64_t unmatched = 0;    // used once and on no boundary: a crack
  std::uint64_t overshared = 0;   // used three or more times
  std::uint64_t same_orientation = 0;  // used twice with the same induced orientation
  // Sums counts of disjoint sets of facets (blocks, chunks of a stream).
  FacetCounts& operator+=(const FacetCounts& b);
};

// Counts a facet used by one simplex on each boundary it lies on (`kinds`: the FacetKind bits of
// tviv/geometry/boundary.hpp). Returns false, counting it unmatched, if it lies on none: a crack.
bool count_boundary_facet(FacetCounts& counts, std::uint32_t kinds);

struct VolumeCounts {
  std::uint64_t positive = 0, inverted = 0, zero = 0, zero_forced = 0;
  std::uint64_t wrong = 0;     // negative at the table's vertex positions (fail)
  std::uint64_t vertical = 0;  // flat at the table's vertex positions and not wrong (judged a
                               // step towards the interpolated positions, the table's
                               // lifted-isosurface orientation)
  std::uint64_t vertical_undecided = 0;  // of those, judged at their real points only (the
                                         // step's first order vanishes)
  double total = 0.0;  // signed 4-volume
};

// What the checks need to know about where the volume came from.
struct VolumeContext {
  std::shared_ptr<const Grid> grid;
  std::vector<double> times;  // time of every step of the series (global step index)
  std::size_t first_step = 0, last_step = 1;
  double alpha = 0.0, beta = 0.0;
  int handedness = 0;  // grid_handedness(*grid); 0 = compute it where needed
};

// grid_handedness (tviv/geometry/extract.hpp) is the one orientation extraction lists every
// hexahedral cell with; the orientation check reads the table's vertex positions with it.

ConsistencyCheck check_facets(const SimplexMesh4& mesh, const BoundaryClassifier& classifier,
                              FacetCounts* counts = nullptr);

// check_facets with some faces left to another check: a face (its first FacetRecord of the
// sorted facets) for which `defer` is true is neither counted nor judged, and each of its uses
// goes to `deferred` instead (a spatial block's faces on its seams, block_seams.hpp, paired
// across blocks there). An empty `defer` is check_facets.
using FacetDeferral = std::function<bool(const FacetRecord&)>;
using DeferredFacetSink = std::function<void(const FacetRecord&)>;
ConsistencyCheck check_facets_deferring(const SimplexMesh4& mesh,
                                        const BoundaryClassifier& classifier,
                                        const FacetDeferral& defer,
                                        const DeferredFacetSink& deferred,
                                        FacetCounts* counts = nullptr);
// check_facets' detail line for `counts` (shared with the checks that sum its counts).
std::string facet_detail(const FacetCounts& counts);

// How the facet check is run, here and in StreamingConsistency (consistency_stream.hpp).
struct FacetCheckForm {
  // The interval table of the extraction (4-cube for hexahedral grids, tetrahedron x time
  // prism for tetrahedral ones): the facet certificate against it. Without it the check is
  // exhaustive (check_facets).
  const IntervalTable* table = nullptr;
  bool exhaustive = false;  // check_facets even where a table is given (--exhaustive-checks)
  // The step values the certificate recomputes the case codes from (streamed pieces that carry
  // them, ExtractedPiece::values0/1, do not need it).
  const TimeSeries* series = nullptr;
};

// The facet certificate on a whole volume: the volume cut into its step pairs (by
// simplex_cell; a pair also holds the previous pair's points on its first step, so that a
// point duplicated across the step two pairs share is caught) and each pair certified as the
// streamed check certifies it. On a volume that passes, check_facets' report (name, counts,
// detail); on one that fails, the first cell that differs from its table entry. A volume whose
// simplices are not listed pair by pair in step order, or that lacks keys, values or
// simplex_cell, is checked by check_facets instead (its detail says so): the certificate's
// simplex indices are run offsets within a pair.
ConsistencyCheck check_facets_certified(const SimplexMesh4& mesh, const VolumeContext& context,
                                        const BoundaryClassifier& classifier,
                                        const IntervalTable& table, const TimeSeries& series,
                                        FacetCounts* counts = nullptr);

ConsistencyCheck check_simplex_orientations(const SimplexMesh4& mesh, const VolumeContext& context,
                                            VolumeCounts* counts = nullptr);
// The orientation check's detail line (shared with the streamed check, which sums the counts).
std::string orientation_detail(std::uint64_t simplices, const VolumeCounts& counts);

// |total - expected| <= relative_tolerance * max(|expected|, domain_volume) passes.
ConsistencyCheck check_total_volume(const SimplexMesh4& mesh, double expected,
                                    double domain_volume, const std::string& what,
                                    double relative_tolerance = 1e-9);

// Volume of {x in [lo, hi] : alpha <= g . x + offset <= beta} in 4D, in closed form (inclusion-
// exclusion over the box's vertices).
double linear_slab_volume(const std::array<double, 4>& lo, const std::array<double, 4>& hi,
                          const std::array<double, 4>& gradient, double offset, double alpha,
                          double beta);
// Volume of {x in [lo, hi] : g . x <= b} in 4D.
double halfspace_box_volume(const std::array<double, 4>& lo, const std::array<double, 4>& hi,
                            const std::array<double, 4>& gradient, double b);

// The faces on step k against the 3D interval volume of step k from `table3` (3-cube or
// tetrahedron interval table); the worst offender is the first extra or missing tetrahedron
// (by its keys) or the first vertex at another position. The detail also gives the geometric
// slice_at_time at t_k (tets and volume; not a pass criterion).
ConsistencyCheck check_slice_at_step(const SimplexMesh4& mesh, const TimeSeries& series,
                                     std::size_t k, const VolumeContext& context,
                                     const IntervalTable& table3);

// TetGen's self-intersection detection on a triangle surface. Points are merged by exact
// coordinates and triangles that become degenerate (repeated or collinear points) are left out
// and counted in `detail` (TetGen aborts on them).
ConsistencyCheck check_surface_self_intersections(const TriMesh3& surface, const std::string& name);

// The "surfaces" check: `start`'s pieces at t1 and `end`'s at t2 (the same pieces for a whole
// volume; a streamed check passes its first and last pair's). As oriented chains, by exact point
// coordinates (the pieces copy the volume's points): the slice's boundary (its tets' faces,
// opposite ones cancelling) minus the alpha and the beta surface must leave only triangles on
// the grid's boundary. A triangle with two coincident points is a zero chain (counted as
// "degenerate"; a crossing at a node makes them, and flat tets there cancel so). A surface
// triangle left over is not a boundary triangle of the slice with its orientation, or is named
// twice ("not_boundary"), or on both surfaces ("on_two_surfaces"); a slice triangle left over
// off the grid's boundary is "uncovered"; a surface point whose f is not the surface's isovalue
// (exact: a crossing carries it) is "wrong_value". The grid's boundary is decided on regular
// grids (its box's planes, exact comparison); on other grids it is not decidable from
// coordinates alone and leftover slice triangles are counted in skipped_items. worst: the first
// offence in (t1 before t2, alpha before beta, triangle) order; worst_index its surface
// triangle (worst_kind "triangle"; -1 for an uncovered one).
ConsistencyCheck check_boundary_surfaces(const BoundaryPieces& start, const BoundaryPieces& end,
                                         const Grid& grid, double alpha, double beta);

struct ValidateOptions {
  bool facets = true;
  bool orientations = true;
  // The checks that read the boundary pieces at the first and last step: TetGen on the four
  // surfaces (a child process per surface) and, unless `surfaces` is off, check_boundary_surfaces.
  // Off, neither runs (a streamed extraction then need not keep its first and last pair).
  bool tetgen = true;
  bool surfaces = true;
  const IntervalTable* table3 = nullptr;  // slices at t1 and t2 against it, when set
  const TimeSeries* series = nullptr;     // needed for the slice checks
  std::optional<double> expected_volume;  // the closed form, when the field has one
  std::string expected_volume_what;
};

struct ConsistencyReport {
  std::vector<ConsistencyCheck> checks;
  FacetCounts facets;
  VolumeCounts volumes;
  std::uint64_t simplices = 0, vertices = 0;
  bool passed() const;
  const ConsistencyCheck* find(const std::string& name) const;
  std::string summary() const;  // one line per check
};

// Every check `options` asks for. The facet check's form is `form`'s (certificate by default
// when a table is given; the series is form.series, else options.series).
ConsistencyReport validate_interval_volume(const SimplexMesh4& mesh, const VolumeContext& context,
                                           const ValidateOptions& options,
                                           const FacetCheckForm& form = {});

// The checks that read the boundary pieces at the first and last step (options.tetgen and
// options.surfaces), appended to `report`: `first` and `last` are meshes that reach the first and
// the last step (the whole volume twice, or a streamed check's first and last pair).
void add_end_step_checks(ConsistencyReport& report, const SimplexMesh4& first,
                         const SimplexMesh4& last, const VolumeContext& context,
                         const BoundaryClassifier& classifier, const ValidateOptions& options);

VolumeContext volume_context(const TimeSeries& series, std::size_t first_step,
                             std::size_t last_step, double alpha, double beta);

// The report as `tviv validate --json` prints it under "validation" (and the Python module's
// validate() returns): passed, every check (to_json), the facet and simplex-volume counts.
nlohmann::json report_json(const ConsistencyReport& r);

}  // namespace tviv
