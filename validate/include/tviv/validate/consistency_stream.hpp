#pragma once
// The checks of validate_interval_volume (consistency.hpp) run on the pieces of
// extract_interval_volume_streaming, one step pair at a time, so that a validated extraction
// of a long series needs the memory of a few pairs, not of the whole volume.
//
// The report is the one validate_interval_volume gives on the concatenated volume (same counts,
// verdicts, worst offenders with global simplex indices, and a bit-identical total volume,
// summed in the same order): two pairs can only share facets that lie in their common time
// step t_k, so a pair's facets in t_k are held until the next pair arrives and are then counted
// together with that pair's facets in t_k, exactly as the whole-volume check would group them.
// Everything else is counted as soon as its pair arrives.
//
// The facet check has two forms. The exhaustive one (FacetCheckForm::exhaustive, or no table
// given) is check_facets' per-facet form above: every facet sorted and counted. The default,
// given the table the volume claims to come from, is a certificate that costs a fraction of it
// (validate/src/facet_certificate.cpp says what it proves): every cell's simplices are checked
// to be exactly its table entry's (case code recomputed from the step values, vertex keys,
// one orientation sign per cell; no two points with one key), each distinct entry's own facets
// and each distinct pairing of two entries on a common 3-face (case, case, face, relative
// sign) are checked once, and facets used once are classified one by one. On a volume that
// passes, its counts are check_facets' counts; on one that fails, both forms fail, but the
// certificate names the first cell that differs from its table entry (a dropped, duplicated,
// flipped or re-triangulated simplex), where the per-facet form names a facet.
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "tviv/validate/consistency.hpp"

namespace tviv {

// How the facet check is run: FacetCheckForm (consistency.hpp).

// What the checks found on one contiguous block of pairs, to be merged with the other blocks'
// (a distributed run: each rank checks its own block; distributed_checks.cpp). Counts are the
// block's; worst offenders carry global simplex indices and space-time cells.
struct StreamingPartial {
  std::uint64_t simplices = 0, points = 0;
  // facets (certificate or exhaustive form; worst_rank is the form's offence rank, 0 = none)
  FacetCounts facet_counts;
  std::uint64_t facet_failures = 0;
  int facet_worst_rank = 0;
  std::int64_t facet_worst_cell = -1, facet_worst_simplex = -1;
  std::string facet_worst;
  // orientations; volume_counts.total is the block's volumes summed from 0 in order (the total
  // itself is folded in global order from block to block, send_volumes_to)
  VolumeCounts volume_counts;
  std::uint64_t orientation_failures = 0;
  std::string orientation_worst;
  std::int64_t orientation_worst_simplex = -1, orientation_worst_cell = -1;
  double orientation_worst_value = 0.0;
  // The volume's first and last pair (pair meshes as the end-step checks read them), when the
  // block holds them.
  std::optional<SimplexMesh4> first_pair, last_pair;
};

class StreamingConsistency {
 public:
  // `context` describes the whole extraction (all its steps); `options` as for
  // validate_interval_volume: facets, orientations, the expected volume, and the slice and TetGen
  // checks at the first and last step (run on the first and last pair, the only ones that reach
  // those steps; those two pairs are kept until finish()).
  StreamingConsistency(const VolumeContext& context, const ValidateOptions& options,
                       const FacetCheckForm& form = {});
  ~StreamingConsistency();
  StreamingConsistency(const StreamingConsistency&) = delete;
  StreamingConsistency& operator=(const StreamingConsistency&) = delete;

  // The pieces in order, as extract_interval_volume_streaming hands them over.
  void add(const ExtractedPiece& piece);
  ConsistencyReport finish();

  // --- A block of pairs (one rank's share of a distributed run) ---
  // Before the first add of a block that does not start at the volume's first pair: the pair
  // before the block (another block's last, in the whole volume's numbering, its first simplex
  // at global index `first_simplex`; `carried` and `carried_ids` are the points of the pair
  // before it that it refers to, with their global indices) is taken for what the next pair
  // needs from it (its points on the step they share; its facets there, held or certified)
  // and counts nothing. The block's pairs are then checked as the whole stream checks them:
  // the facets on the block's first step are paired with that pair's as one process pairs them.
  void start_after(const ExtractedPiece& previous, std::uint64_t first_simplex,
                   const SimplexMesh4& carried, std::span<const std::uint64_t> carried_ids);
  // Each simplex's 4-volume, in order, instead of adding them up here: a block after the first
  // cannot sum them, since the total is summed in global simplex order (bit-identical to one
  // process) and starts from the earlier blocks' sum.
  void send_volumes_to(std::function<void(std::span<const double>)> sink);
  // The block's findings (instead of finish()).
  StreamingPartial partial();
  // The whole volume's report from every block's findings, in block order, and the total
  // 4-volume summed in global simplex order (this object's own pieces are replaced by them).
  ConsistencyReport finish_blocks(std::span<const StreamingPartial> blocks, double total);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tviv
