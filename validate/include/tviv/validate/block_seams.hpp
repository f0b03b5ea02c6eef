#pragma once
// The facet check over a volume extracted in spatial blocks (geometry/spatial_blocks.hpp), with
// the faces on the blocks' seams paired across blocks, as one rank per block would run it:
//
//  1. each block runs check_block_facets on its own mesh: every 3-face is judged as check_facets
//     judges it (interior pair, boundary, crack, overshared, same orientation), except a face
//     whose every vertex lies on the block's seam nodes (a node vertex on one; a crossing with
//     both edge ends on them), which another block may share: all its uses are handed on as
//     SeamFacets instead;
//  2. the blocks' seam facets are exchanged (encode_seam_facets / decode_seam_facets: the wire
//     form, kSeamFacetWireBytes each) and check_seam_facets pools them: a face is identified by
//     its four VertexKeys (the whole grid's, the same in every block), so a face used once on
//     each side of a seam is an interior pair (opposite orientations expected), and one used
//     once in all is judged by the whole grid's BoundaryClassifier, a crack if it is on no
//     boundary;
//  3. the counts are summed (merge_block_facet_checks).
// Each face is counted by exactly one of the block checks or the seam check, and every use of a
// seam face reaches the seam check, so the summed FacetCounts equal check_facets on the whole
// volume (the faces, interior pairs, boundary kinds, cracks, oversharing and orientation
// mismatches), and a crack at a seam (a simplex missing, or its table entry changed, on one
// side) is reported like any other.
//
// Exchange: the pooled check needs every use of a seam face in one place. For a structured split
// a seam face lies in one seam plane (a face in two planes at once lies in a line x time: only
// zero-volume simplices have one), so pairing each block's list with its neighbours' across each
// plane is enough; SeamFacet::plane says which. Tetrahedral blocks share faces, not planes: pool
// the lists of blocks that share seam nodes (or all of them).
//
// Orientation: SeamFacet::keys are ascending; sign is the induced orientation of the face in its
// simplex (vertex i dropped: (-1)^i times the simplex's order of the other four) relative to that
// ascending key order, so the two uses of an interior face have opposite signs.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "tviv/core/meshes.hpp"
#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/spatial_blocks.hpp"
#include "tviv/validate/consistency.hpp"

namespace tviv {

struct SeamFacet {
  std::array<VertexKey, 4> keys{};  // ascending
  std::int8_t sign = 1;             // +1 or -1 relative to the ascending keys
  // Where the face lies: 2 axis + (side > 0) for the block's seam plane on a structured grid; 6 /
  // 7 for a face on the earlier / later step of its pair (defer_step_faces); -1 otherwise
  // (tetrahedral seams).
  std::int8_t plane = -1;
  std::int32_t block = -1;          // the block whose simplex uses it
  std::uint64_t cell = 0;           // that simplex's space-time cell (whole grid's id)
  friend bool operator==(const SeamFacet&, const SeamFacet&) = default;
};

// Wire form of one seam facet: per key a (8 bytes), b (8), level (1); then sign (1), plane (1),
// block (4), cell (8), all little-endian.
inline constexpr std::size_t kSeamFacetWireBytes = 4 * 17 + 1 + 1 + 4 + 8;
std::vector<std::uint8_t> encode_seam_facets(std::span<const SeamFacet> facets);
// Throws InputError (parameter "seam facets") if the size is not a multiple of the wire size.
std::vector<SeamFacet> decode_seam_facets(std::span<const std::uint8_t> bytes);

struct BlockFacetCheck {
  ConsistencyCheck check;       // the block's own faces (name "facets"; worst: block simplex)
  FacetCounts counts;           // of the faces judged here
  std::vector<SeamFacet> seam;  // the deferred uses, in the block's sorted-facet order
};

// Step 1 for block `block` of `blocks`, on its mesh (extract_block; keys, values and
// simplex_cell needed). `classifier` is the whole grid's (BoundaryClassifier of the series).
// Streamed by step pairs (the block's PairVolume meshes, stream_block_pair_volumes), pass
// defer_step_faces: a face with every vertex on one step strictly between the classifier's
// first and last step is then deferred too (plane 6 on its pair's earlier step, 7 on the later),
// to be pooled with the next pair's plane-6 faces of the same block, as a rank keeps them from
// one pair to the next; seam faces are then per pair. Pooling every pair's lists of every block
// gives the whole volume's counts.
BlockFacetCheck check_block_facets(const SimplexMesh4& block_mesh, const BlockDecomposition& blocks,
                                   int block, const BoundaryClassifier& classifier,
                                   bool defer_step_faces = false);

// Step 2: every seam facet in `lists` (any number of blocks' lists, any order: the result does
// not depend on it), grouped by keys and judged. worst_kind "cell": worst_index and worst_cell
// are the offending use's space-time cell; the worst text names its block.
ConsistencyCheck check_seam_facets(std::span<const std::vector<SeamFacet>> lists,
                                   const BoundaryClassifier& classifier,
                                   FacetCounts* counts = nullptr);

// Step 3: the block checks and the seam check as one "facets" check: counts summed, passed
// and-ed, detail as check_facets', the worst offender of the first failing part (blocks in
// order, then the seam check), its text prefixed with "block b: " or "seam: ".
ConsistencyCheck merge_block_facet_checks(std::span<const BlockFacetCheck> blocks,
                                          const ConsistencyCheck& seam,
                                          const FacetCounts& seam_counts,
                                          FacetCounts* counts = nullptr);

// Steps 1 to 3 in one process, over every block's mesh (blocks[b] is block b's).
ConsistencyCheck check_facets_in_blocks(std::span<const SimplexMesh4> block_meshes,
                                        const BlockDecomposition& blocks,
                                        const BoundaryClassifier& classifier,
                                        FacetCounts* counts = nullptr);

// Seam-facet figures of a block check (for reports and the scaling model: what a rank sends).
struct SeamTraffic {
  std::uint64_t facets = 0;  // seam facet uses handed on
  std::uint64_t bytes = 0;   // facets * kSeamFacetWireBytes
};
SeamTraffic seam_traffic(const BlockFacetCheck& block);

}  // namespace tviv
