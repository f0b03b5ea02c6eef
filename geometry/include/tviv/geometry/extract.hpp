#pragma once
// Extraction of the 4D interval volume alpha <= f(x, y, z, t) <= beta as 4-simplices.
//
// Cells are a spatial cell times a time interval [t_k, t_k+1]: a hexahedron gives a 4-cube (table
// vertex i = cell vertex i & 7 at time step k + (i >> 3)), a tetrahedron gives a prism (table
// vertex v + 4 * layer = local tet vertex v at step k + layer). Every output vertex is named by a
// VertexKey (meshes.hpp): a space-time node inside the interval, or (space-time edge, isovalue).
// Neighbouring cells therefore share vertices exactly; no coordinates are compared.
//
// Determinism: cells are cut into chunks of a fixed size (independent of the thread count), each
// chunk fills its own buffer, and the buffers are merged in cell order; vertices are numbered by
// first use in that order. So the output is bit-identical at any thread count.
//
// Orientation (signed-volume policy, DESIGN.md section 1): the table's simplices are positive in
// the table's own coordinates; a cell's are listed so that they are positive where the map from
// the table's polytope to the cell preserves orientation. Hexahedral cells are listed by ONE sign
// for the whole grid, grid_handedness(): +1 for regular grids, and for curvilinear grids the
// sign most cells' centre Jacobians have. So a left-handed grid (a mirror image) comes out
// positive, while a folded cell, whose Jacobian has the other sign, gives negative simplices that
// cancel the volume it overlaps instead of counting it twice. Tetrahedral cells are listed by
// their own exact orientation (orient3d): the prism table takes their nodes in ascending id
// order, which says nothing about the orientation, and each tet is affine.
//
// Memory: one step pair is loaded at a time; extract_interval_volume's output grows with the
// output, extract_interval_volume_streaming hands each pair's piece to a sink instead.
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "tviv/core/grid.hpp"
#include "tviv/core/meshes.hpp"
#include "tviv/core/time_series.hpp"
#include "tviv/geometry/interval_table.hpp"

namespace tviv {

// The tables extraction needs: the 4-cube interval table for hexahedral grids, the
// tetrahedron x time prism interval table for tetrahedral grids. Only the one the grid needs
// must be set.
struct ExtractTables {
  const IntervalTable* cube4 = nullptr;
  const IntervalTable* prism = nullptr;
};

struct ExtractOptions {
  double alpha = 0.0;
  double beta = 0.0;
  std::size_t first_step = 0;                                         // inclusive
  std::size_t last_step = std::numeric_limits<std::size_t>::max();    // inclusive; max = last
  std::int64_t chunk_cells = 2048;  // cells per task; fixed, so the output ignores thread count
  bool parallel = true;
  bool count_distinct_cases = false;  // costs a set insertion per crossed cell
  // The spatial cells to extract: strictly ascending cell ids of the grid (a spatial block,
  // spatial_blocks.hpp); empty = every cell. Keys, positions, orientation (grid_handedness of the
  // whole grid) and simplex_cell stay those of the whole grid, so each cell gives exactly the
  // simplices it gives in the whole extraction. Non-owning: the ids must outlive the call.
  std::span<const std::int64_t> cells;
};

// Counters and time per phase. Phase times are summed over worker threads (thread-seconds).
struct ExtractStats {
  std::uint64_t step_pairs = 0;
  std::uint64_t cells_visited = 0;
  std::uint64_t cells_trivial = 0;    // all below alpha or all at/above beta: no lookup
  std::uint64_t cells_crossed = 0;    // looked up in the table (may still give no simplex)
  // Of the cells that gave simplices: listed reversed (every one of a left-handed curvilinear
  // grid; negatively listed tetrahedra), folded (curvilinear hexahedra whose centre Jacobian
  // opposes the grid's handedness: their simplices come out negative), and of zero orientation
  // (centre Jacobian or tetrahedron).
  std::uint64_t cells_flipped = 0;
  std::uint64_t cells_folded = 0;
  std::uint64_t cells_degenerate = 0;
  std::uint64_t simplices = 0;
  std::uint64_t vertices = 0;
  std::uint64_t distinct_cases = 0;   // when ExtractOptions::count_distinct_cases
  // Table counters over this extraction (differences of IntervalTable::stats()).
  std::uint64_t lookups = 0, hits = 0, misses = 0;
  double miss_seconds = 0.0;
  double load_seconds = 0.0;    // loading step values
  double scan_seconds = 0.0;    // labels and case codes
  double lookup_seconds = 0.0;  // table lookups (includes misses)
  double emit_seconds = 0.0;    // vertex keys, positions, chunk buffers
  double merge_seconds = 0.0;   // joining chunk buffers in cell order
  double total_seconds = 0.0;   // wall clock
};

// Extracts steps first_step..last_step of `series`. Throws InputError for alpha > beta, NaN
// isovalues, a step range outside the series or fewer than two steps, a missing table, and
// ExtractOptions::cells not strictly ascending or outside the grid.
SimplexMesh4 extract_interval_volume(const TimeSeries& series, const ExtractTables& tables,
                                     const ExtractOptions& options, ExtractStats* stats = nullptr);

// One step pair's share of the output, handed to a sink as soon as the pair is merged. Its
// points are the ones first used by this pair, with global indices first_point, first_point + 1,
// ... (so concatenating the pieces in order gives extract_interval_volume's mesh exactly); its
// simplices use global indices and may name points of the previous pair (on step `step`).
struct StreamStart;  // pipeline.hpp
struct ExtractedPiece {
  std::size_t step = 0;            // the pair is steps step, step + 1 (global indices)
  std::uint64_t first_point = 0;   // global index of mesh.points[0]
  SimplexMesh4 mesh;               // this pair's new points and its simplices
  // The values of steps `step` and `step + 1` at every grid node (valid during the sink call).
  std::span<const double> values0, values1;
  // Set on the first piece of a stream that begins after pairs handled elsewhere (a distributed
  // run's block, apps/tviv/distributed.hpp); null otherwise (valid during the sink call).
  const StreamStart* start = nullptr;
};
using ExtractSink = std::function<void(const ExtractedPiece&)>;

// The streaming form: memory holds two steps' values, one pair's piece and the keys on the
// shared step, whatever the number of steps. extract_interval_volume is this with a sink that
// appends every piece (append_piece).
void extract_interval_volume_streaming(const TimeSeries& series, const ExtractTables& tables,
                                       const ExtractOptions& options, const ExtractSink& sink,
                                       ExtractStats* stats = nullptr);
void append_piece(SimplexMesh4& mesh, const ExtractedPiece& piece);

// Checks alpha, beta (finite, alpha <= beta) and the step range; `source` names the series.
void check_extract_options(const TimeSeries& series, const ExtractOptions& options);

// The 3D interval volume of one step, straight from a 3D interval table (make_cube(3) for
// hexahedral grids, make_simplex(3) for tetrahedral ones): the independent reference for time
// slices at t = t_k. Serial; tets oriented as the 4D extraction orients its cells (above).
// `keys` (optional) gets each point's key, with spatial node ids (step 0).
TetMesh3 extract_interval_volume_3d(const Grid& grid, std::span<const double> values, double alpha,
                                    double beta, const IntervalTable& table, double time = 0.0,
                                    std::vector<VertexKey>* keys = nullptr);

// --- Building blocks (exposed for tests and benchmarks) ---

// The one orientation sign of a grid's hexahedral cells (see Orientation above): +1 for regular
// grids; for curvilinear grids -1 if more cells have a negative centre Jacobian (the exact sign
// of det of the cell's averaged edge vectors along i, j, k) than a positive one, else +1 (ties
// and all-degenerate grids: +1). Tetrahedral grids: +1 (not used).
int grid_handedness(const Grid& grid);

struct VertexKeyHash {
  std::size_t operator()(const VertexKey& k) const noexcept {
    std::uint64_t h = k.a * 0x9E3779B97F4A7C15ull ^ (k.b + 0x632BE59BD9B4E019ull + (h_rot(k.a)));
    h ^= std::uint64_t{k.level} << 63;
    h ^= h >> 31;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 29;
    return static_cast<std::size_t>(h);
  }
  static std::uint64_t h_rot(std::uint64_t x) { return (x << 27) | (x >> 37); }
};

// The bare scan: every cell's case code for the step pair (values0 at t_k, values1 at t_k+1), in
// cell order. The floor that extraction is compared against in the benchmarks.
std::vector<std::uint64_t> scan_case_codes(const Grid& grid, std::span<const double> values0,
                                           std::span<const double> values1, double alpha,
                                           double beta, bool parallel = true);

// Interval case code of labels: sum digit(v) * 3^v, vertex 0 least significant.
std::uint64_t interval_case_code(std::span<const double> values, double alpha, double beta);

// The case code with every digit 0 (all below) or every digit 2 (all at or above beta): empty.
bool is_trivial_case(std::uint64_t code, int vertex_count);

// Space-time node id of spatial node n at step k.
inline SpaceTimeNode space_time_node(std::int64_t n, std::size_t k, std::int64_t node_count) {
  return static_cast<SpaceTimeNode>(n) +
         static_cast<SpaceTimeNode>(k) * static_cast<SpaceTimeNode>(node_count);
}

// Key of iso-vertex `code` of an interval entry on `polytope`, with table vertex v at space-time
// node st[v].
VertexKey iso_vertex_key(const Polytope& polytope, int code, std::span<const SpaceTimeNode> st);

// Order in which a tetrahedron's nodes are given to the prism table: ascending global node id.
// The tables insert points in colex order (table_generation.hpp), which on any face of the
// simplex is a function of the relative order of the face's vertex indices; with local order =
// global order, the two prisms that share a face therefore triangulate it identically.
std::array<std::int64_t, 4> prism_local_order(std::span<const std::int64_t> tet_nodes);

// Values along an edge: the point where f = iso between nodes a (value fa) and b (value fb),
// computed from the lower key endpoint so that every cell gets the same bits.
inline double edge_parameter(double fa, double fb, double iso) { return (iso - fa) / (fb - fa); }

// Signed 4-volume of a 4-simplex (det / 24), in double (for reports; decisions use predicates).
double simplex_volume4(const std::array<double, 4>& p0, const std::array<double, 4>& p1,
                       const std::array<double, 4>& p2, const std::array<double, 4>& p3,
                       const std::array<double, 4>& p4);
double total_volume4(const SimplexMesh4& mesh);

// Signed volume of a tetrahedron (det / 6) and the sum over a mesh.
double tet_volume3(const std::array<double, 3>& p0, const std::array<double, 3>& p1,
                   const std::array<double, 3>& p2, const std::array<double, 3>& p3);
double total_volume3(const TetMesh3& mesh);

}  // namespace tviv
