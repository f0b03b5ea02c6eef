#pragma once
// The pipeline as one API: the tables a grid needs, the interval volume of a series (whole or as
// a stream of step pairs), and its projection (whole or per pair), with the classifier kernel
// chosen at run time. Commands, benchmarks and notebooks call these instead of wiring tables,
// ExtractOptions and ProjectOptions themselves, so the conventions below are stated and kept
// here once:
//  - the interval table follows the grid's cell kind: the 4-cube for hexahedral grids, the
//    tetrahedron x time prism for tetrahedral ones (extract.hpp);
//  - projection options made by projection_options() carry the grid's spatial node count, so the
//    structural shortcut for projections along +-t is on (ProjectOptions::spatial_node_count:
//    forgetting it silently turns the shortcut off);
//  - a kernel named at run time is dispatched to the template once per call, not per simplex.
//
// Streaming: stream_pair_volumes hands on one step pair at a time as a SELF-CONTAINED mesh
// (local point indices, with each point's global index), so any per-simplex stage (projection,
// the thickness validators, a renderer) can run on it and drop it. Memory holds two steps'
// values, the previous pair's points and the current pair, whatever the number of steps. A pair
// references only its own new points and those first used by the pair before it (its cells span
// steps k, k+1; points of earlier pairs lie at steps < k or on time edges before t_k).
#include <cstdint>
#include <functional>
#include <memory>
#include <string_view>
#include <vector>

#include "tviv/core/grid.hpp"
#include "tviv/core/meshes.hpp"
#include "tviv/core/time_series.hpp"
#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "tviv/geometry/project.hpp"

namespace tviv {

// The interval table of a grid's space-time cell, owned, and the view extraction takes.
struct GridTables {
  CellKind kind = CellKind::Hexahedron;
  std::unique_ptr<IntervalTable> interval;  // 4-cube (hexahedra) or tet x time prism
  ExtractTables view() const;
};

// The 4D interval table for `grid` (TableOptions as for make_interval_table; a cache file is only
// used for the lazily cached 4-cube table).
GridTables make_grid_tables(const Grid& grid, const TableOptions& options = {});

// The 3D interval table of the grid's spatial cell (3-cube or tetrahedron): the independent
// reference for time slices (extract_interval_volume_3d).
std::unique_ptr<IntervalTable> make_slice_table(const Grid& grid);

// Extraction options for [alpha, beta] over steps first..last (inclusive; max = to the end).
ExtractOptions interval_options(double alpha, double beta, std::size_t first_step = 0,
                                std::size_t last_step = std::numeric_limits<std::size_t>::max());

// The whole 4D interval volume of `series` (extract_interval_volume with the grid's table).
SimplexMesh4 extract_series(const TimeSeries& series, double alpha, double beta,
                            ExtractStats* stats = nullptr);

// --- Projection ---

enum class ProjectionKernel : std::uint8_t {
  filtered = 0,  // FilteredExactKernel: static filter, then CGAL exact (the default)
  exact = 1,     // ExactConstructionsKernel: exact predicates and constructions
  naive = 2,     // NaiveDoubleKernel: plain double, a baseline that can be wrong
};
const char* to_string(ProjectionKernel kernel);
// "filtered", "exact", "naive"; InputError (parameter "--kernel") otherwise.
ProjectionKernel parse_projection_kernel(std::string_view name);

// Projection options for a volume extracted from `grid`: direction, and the spatial node count
// that lets the structural shortcut decide projections along +-t.
ProjectOptions projection_options(const Grid& grid,
                                  const std::array<double, 4>& direction = {0, 0, 0, 1});

// project_simplices / classify_simplices with the kernel chosen at run time.
ThickTetMesh project_simplices(const SimplexMesh4& mesh, const ProjectOptions& options,
                               ProjectionKernel kernel, ProjectStats* stats = nullptr);
std::vector<SimplexProjection> classify_simplices(const SimplexMesh4& mesh,
                                                  const ProjectOptions& options,
                                                  ProjectionKernel kernel,
                                                  ProjectStats* stats = nullptr);
// project_simplices into reused buffers (project.hpp: `out` overwritten, its capacity and the
// scratch's kept), with the kernel chosen at run time.
void project_simplices(const SimplexMesh4& mesh, const ProjectOptions& options,
                       ProjectionKernel kernel, ThickTetMesh& out, ProjectionScratch& scratch,
                       ProjectStats* stats = nullptr);

// Adds b's counters and times to a (for per-pair projection stats summed over a stream).
void accumulate(ProjectStats& a, const ProjectStats& b);

// Appends one pair's projected tetrahedra to `all` (a whole projection gathered pair by pair):
// point indices shifted past all's points, tet_source by `source_offset` (the simplices of the
// pairs before). The pairs of one extraction share one origin, which `all` takes.
void append_projected(ThickTetMesh& all, const ThickTetMesh& part, std::uint32_t source_offset);

// --- Streams of step pairs ---

// One step pair as a self-contained mesh (see Streaming above). `mesh` uses local indices;
// global_point[i] is local point i's index in the whole volume (extract_interval_volume's mesh),
// so concatenating the pairs' simplices through global_point gives that mesh's simplices.
struct PairVolume {
  std::size_t step = 0;        // steps step, step + 1 (global indices in the series)
  std::size_t pair_index = 0;  // 0-based among the extracted pairs
  std::size_t pair_count = 0;  // pairs in the whole stream
  SimplexMesh4 mesh;
  std::vector<std::uint64_t> global_point;
  std::span<const double> values0, values1;  // the two steps' node values (valid in the sink)
  const ExtractedPiece* piece = nullptr;     // the raw piece (global indices; valid in the sink)
};
using PairVolumeSink = std::function<void(const PairVolume&)>;

// Where a stream begins after pairs handled elsewhere (a distributed run's block of pairs,
// apps/tviv/distributed.hpp): how many pairs come before it, and the points of the pair before
// it that its first piece names (global indices increasing, with their coordinates, keys and
// values: the same points the earlier pair made, so the pair is the one-process pair).
struct StreamStart {
  std::size_t pairs_before = 0;
  std::uint64_t simplices_before = 0;  // the pairs before's 4-simplices (a global simplex base)
  std::vector<std::uint64_t> global;
  std::vector<std::array<double, 4>> points;
  std::vector<VertexKey> keys;
  std::vector<double> values;
};

// Turns the raw pieces of extract_interval_volume_streaming, in order, into self-contained pairs.
// A piece with a StreamStart (ExtractedPiece::start) continues from it: pair_index counts the
// pairs before, and the earlier pair's points it names come from it.
class PairAssembler {
 public:
  explicit PairAssembler(std::size_t pair_count = 0) { pair_.pair_count = pair_count; }
  // Throws std::logic_error if a simplex names a point older than the previous pair.
  const PairVolume& add(const ExtractedPiece& piece);

 private:
  void resume(const StreamStart& start);
  PairVolume pair_;
  // The previous piece's new points (global indices prev_first_ .. prev_first_ + size - 1).
  std::uint64_t prev_first_ = 0;
  std::vector<std::array<double, 4>> prev_points_;
  std::vector<VertexKey> prev_keys_;
  std::vector<double> prev_values_;
  std::vector<std::uint32_t> local_of_prev_;  // scratch: previous point -> local index + 1
  std::size_t pairs_ = 0;
};

// Where a stream's raw pieces come from: a function that extracts `options`' steps of `series`
// and hands every piece, in order, to the sink, as extract_interval_volume_streaming does (the
// default, when empty). A distributed run (apps/tviv/distributed.hpp) gives instead the pieces
// other processes extracted, renumbered and in the same order, so every stage downstream sees
// the one-process stream.
using PieceSource = std::function<void(const TimeSeries&, const ExtractTables&,
                                       const ExtractOptions&, const ExtractSink&, ExtractStats*)>;
// `source`'s pieces, or extract_interval_volume_streaming's when `source` is empty.
void extract_pieces(const PieceSource& source, const TimeSeries& series, const ExtractTables& tables,
                    const ExtractOptions& options, const ExtractSink& sink, ExtractStats* stats);

// Streams the interval volume of `series` pair by pair (options as for extraction; the grid's
// table from `tables`). pair_count is known up front.
void stream_pair_volumes(const TimeSeries& series, const GridTables& tables,
                         const ExtractOptions& options, const PairVolumeSink& sink,
                         ExtractStats* stats = nullptr, const PieceSource& source = {});

// One step pair projected: its tetrahedra (points, t, dt; tet_source indexes pair.mesh's
// simplices; tet_class and tet_source empty when the ProjectOptions say tet_provenance =
// false) and the pair's projection counters.
struct ProjectedPair {
  const PairVolume* volume = nullptr;
  ThickTetMesh tets;
  ProjectStats stats;
};
// The sink may take the tetrahedra (std::move(pair.tets)), e.g. to draw them on another thread
// while the next pair is extracted; `volume` is valid only during the call.
using ProjectedPairSink = std::function<void(ProjectedPair&)>;

// Extraction and projection streamed together: each pair is projected as it comes and handed to
// the sink. One ProjectedPair and one ProjectionScratch serve the whole stream: every pair is
// projected into the same arrays (project_simplices with a scratch), which keep the largest
// pair's capacity, so no pair maps, faults in or value-initialises fresh ones; their contents
// are the pair's only during the call (a sink that keeps them moves them out, and the next pair
// then starts from empty arrays). `total` (optional) gets the projection counters summed over
// the pairs.
void stream_projection(const TimeSeries& series, const GridTables& tables,
                       const ExtractOptions& extract, const ProjectOptions& project,
                       ProjectionKernel kernel, const ProjectedPairSink& sink,
                       ExtractStats* extract_stats = nullptr, ProjectStats* total = nullptr,
                       const PieceSource& source = {});

// --- Boundary pieces and slices of a stream ---

// For each boundary piece (BoundaryPieces), the global point index (in the whole volume, as
// PairVolume::global_point) of each of its points.
struct BoundaryGlobalPoints {
  std::vector<std::uint64_t> iso_alpha, iso_beta, volume_start, volume_end;
  std::vector<std::uint64_t> surface_alpha_start, surface_beta_start, surface_alpha_end,
      surface_beta_end;
};

// The boundary pieces of one step pair. `pieces` has the pair's own points (the PairVolume's, in
// order of first use per piece, as extract_boundary_pieces compacts them) and the pair's share
// of the facet counts; global_point says which point of the whole volume each one is.
struct PairBoundary {
  const PairVolume* volume = nullptr;
  BoundaryPieces pieces;
  BoundaryGlobalPoints global_point;
};

// Boundary pieces pair by pair: over a whole stream, the pairs' pieces together are
// extract_boundary_pieces of the whole volume (the same oriented facets by global vertex, the
// same facet counts summed). Two pairs share only 3-faces on their common step t_k (all four
// vertices on step k: nodes of step k, crossings on its spatial edges), so a pair's faces on
// the step after it are held (a step's worth of faces, with the vertices of those used once)
// until the next pair arrives, then counted with that pair's faces on t_k as the whole volume
// counts them: a 3-face used once by each of the two is interior; one used once in all (a
// crack there) is a boundary face of the later pair's pieces. The iso-alpha and iso-beta pieces
// come from every pair; the volumes and surfaces at t1 (t2) only from the pair at the first
// (last) step, since no other pair reaches it.
class PairBoundaryExtractor {
 public:
  // For the stream of steps first_step..last_step of a series on `grid` (as BoundaryClassifier).
  PairBoundaryExtractor(std::shared_ptr<const Grid> grid, std::size_t first_step,
                        std::size_t last_step, double alpha, double beta);
  ~PairBoundaryExtractor();
  PairBoundaryExtractor(const PairBoundaryExtractor&) = delete;
  PairBoundaryExtractor& operator=(const PairBoundaryExtractor&) = delete;
  // The pairs in stream order (the PairVolumes of stream_pair_volumes; their meshes need keys).
  // The result is valid until the next call.
  const PairBoundary& add(const PairVolume& pair);
  const BoundaryClassifier& classifier() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

using PairBoundarySink = std::function<void(const PairBoundary&)>;

// stream_pair_volumes with each pair's boundary pieces (the pair is PairBoundary::volume).
void stream_boundary_pieces(const TimeSeries& series, const GridTables& tables,
                            const ExtractOptions& options, const PairBoundarySink& sink,
                            ExtractStats* stats = nullptr);

// The step k of the pair a slice at time c is taken from, as slice_at_time (slice.hpp) decides
// on the whole volume of steps first..last: vertices at t == c count as below the plane, so c
// in [t_k, t_{k+1}) is cut from pair k only (at an interior step, the later pair), and c at the
// last time from the last pair. slice_at_time(pair.mesh, c, t_first, t_last) is then the whole
// volume's slice. Throws InputError (parameter "--slice") if c is NaN or outside [t_first, t_last].
std::size_t slice_pair_step(const TimeSeries& series, const ExtractOptions& options, double c);

}  // namespace tviv
