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
#include <memory>
#include <optional>
#include <string>

#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "tviv/validate/consistency.hpp"

namespace tviv {

// How the facet check is run: FacetCheckForm (consistency.hpp).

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

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tviv
