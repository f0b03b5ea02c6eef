#pragma once
// Spatial blocks: a grid's cells split into B blocks that share one layer of nodes, each block
// extracted on its own (a rank of a distributed run calls these; nothing here depends on MPI),
// and the blocks' pieces joined back into the whole volume. The conventions, stated once:
//
//  - Split rule (split_into_blocks). Structured grids (regular, curvilinear): a k x l x m
//    product split of the cell index box; axis a with C cells in p parts gives part q the cells
//    [q C / p, (q + 1) C / p) (integer division), so neighbouring blocks share the one layer of
//    nodes between them. For a block count B, the parts come from block_parts: B's prime
//    factors, largest first, each multiplies the parts of the axis with the most cells per part
//    (ties: the lowest axis), so B = 2 halves the longest axis, and 8 on a cube is 2 x 2 x 2.
//    Tetrahedral grids: the tetrahedra ordered by the sum (in double, in node order) of their
//    four nodes' coordinates along the longest axis of the grid's bounds (equal lengths: the
//    lower axis), equal sums by tet id, and cut in that order into B runs, run q holding
//    positions [q T / B, (q + 1) T / B); blocks are slabs along that axis, sharing the nodes of
//    the faces between them (not planes). Blocks are numbered x fastest, then y, then z (the
//    run's place for tetrahedra); every rule is a function of the grid alone.
//  - Global ids. A block is extracted through ExtractOptions::cells on the WHOLE grid: the
//    vertex ids are the whole grid's VertexKeys (space-time node n + k N with N = node_count of
//    the whole grid, and space-time edges between those), positions are the whole grid's (same
//    origin, same bits), every hexahedral cell is listed by the whole grid's handedness, and the
//    table is the whole grid's: a block cell looks up the same entry it does in the whole
//    extraction. simplex_cell is the whole grid's space-time cell id. So every cell gives the
//    same simplices, with the same keys, points and orientation, whichever block extracts it.
//    A block's own point indices (and PairVolume::global_point) number its own stream; across
//    blocks the identity of a vertex is its key, and BlockJoiner turns the blocks' pieces back
//    into the whole extraction's numbering.
//  - Memory: a block still reads whole steps through the TimeSeries (and the extraction caches
//    the whole grid's node positions); reading only a block's node box is left to the I/O layer.
//    What is per block is the work (cells scanned, looked up, emitted) and the output. The
//    commands (`tviv extract|validate --blocks`, apps/tviv/distributed.hpp) read each pair's two
//    steps once and hand the same values to every block of the pair; per block and pair the
//    extraction still computes the digits of every node of the grid (bench/RESULTS.md, Session 8:
//    spatial blocks in the commands, measures what that costs).
//  - Seams: a block's seam nodes are the nodes its cells share with another block's cells. A
//    3-face whose every vertex sits on seam nodes (a node vertex on one; a crossing with both
//    edge ends on them) may be shared with another block; the facet check defers those
//    (validate/block_seams.hpp) and pairs them across blocks.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "tviv/core/grid.hpp"
#include "tviv/core/meshes.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/pipeline.hpp"

namespace tviv {

struct SpatialBlock {
  int index = 0;                        // 0-based block number
  std::array<int, 3> coords{0, 0, 0};   // place in the k x l x m split ({run, 0, 0} for tets)
  Index3 cell_lo{0, 0, 0}, cell_hi{0, 0, 0};  // structured: cells [lo, hi) per axis, nodes [lo, hi]
  std::vector<std::int64_t> cells;       // strictly ascending cell ids of the whole grid
  std::vector<std::int64_t> seam_nodes;  // ascending spatial node ids shared with another block
};

struct BlockDecomposition {
  GridKind grid_kind = GridKind::Regular;
  std::array<int, 3> parts{1, 1, 1};  // structured: blocks per axis; tetrahedral: {B, 1, 1}
  int axis = 0;                       // tetrahedral: the axis the tets are ordered along
  std::int64_t grid_nodes = 0, grid_cells = 0;
  std::vector<SpatialBlock> blocks;
  // Structured: the block next to `block` across its face on `axis` towards side -1 or +1, or -1
  // where that face is the grid's boundary. Tetrahedral: -1 (the seams are not planes).
  int neighbour(int block, int axis, int side) const;
};

// The parts per axis for `block_count` blocks of `grid` (the rule above). Throws InputError
// (parameter "--blocks") for block_count < 1.
std::array<int, 3> block_parts(const Grid& grid, int block_count);

// `block_count` blocks by the rule above. Throws InputError (parameter "--blocks") for
// block_count < 1, or for more parts on an axis than it has cells (more blocks than tetrahedra).
BlockDecomposition split_into_blocks(const Grid& grid, int block_count);
// A structured grid split parts[0] x parts[1] x parts[2] (InputError for a tetrahedral grid, a
// part count < 1 or one above the axis' cells).
BlockDecomposition split_into_blocks(const Grid& grid, const std::array<int, 3>& parts);

// `options` restricted to the block's cells (ExtractOptions::cells views block.cells).
ExtractOptions block_options(const ExtractOptions& options, const SpatialBlock& block);

// One block's interval volume over the options' steps, and as a stream of step pairs (the
// pipeline's stream_pair_volumes on the block's cells; pair_count as for the whole grid, and a
// pair with no simplex in the block is still handed on, empty).
SimplexMesh4 extract_block(const TimeSeries& series, const GridTables& tables,
                           const ExtractOptions& options, const SpatialBlock& block,
                           ExtractStats* stats = nullptr);
void stream_block_pair_volumes(const TimeSeries& series, const GridTables& tables,
                               const ExtractOptions& options, const SpatialBlock& block,
                               const PairVolumeSink& sink, ExtractStats* stats = nullptr);

// Joins the blocks' meshes of one step pair (their PairVolume::mesh, with keys, values and
// simplex_cell; any order of blocks) into the piece the whole extraction streams for that pair:
// simplices in space-time cell order (a cell's own simplices in its block's order, which is
// its table entry's), points numbered by first use after the previous pairs' (the points on the
// shared step keep their numbers). Feeding every pair in step order gives, piece by piece,
// extract_interval_volume_streaming's pieces (append_piece: extract_interval_volume's mesh) bit
// for bit. Rank 0 of a block-split run calls this on the gathered block pairs before writing.
class BlockJoiner {
 public:
  explicit BlockJoiner(std::int64_t grid_nodes) : grid_nodes_(grid_nodes) {}
  // The pieces of pair `step` (steps step, step + 1). Throws std::logic_error if a block mesh
  // lacks keys or simplex_cell, or a cell's simplices come from two blocks. The result is valid
  // until the next call; its values0/values1 are empty (the caller sets them to the pair's step
  // values before handing the piece to a stream's sinks, as `tviv extract --blocks` does).
  ExtractedPiece& add(std::size_t step, std::span<const SimplexMesh4* const> blocks);

 private:
  std::int64_t grid_nodes_ = 0;
  std::uint64_t point_total_ = 0;
  std::vector<std::pair<VertexKey, std::uint32_t>> shared_;  // sorted by key: the later step's
  ExtractedPiece piece_;
};

// The whole volume from the blocks' whole-range meshes (extract_block of every block):
// BlockJoiner over the pairs, appended (equal to extract_interval_volume's mesh bit for bit).
SimplexMesh4 join_block_volumes(std::span<const SimplexMesh4> blocks, std::int64_t grid_nodes,
                                std::int64_t grid_cells);

}  // namespace tviv
