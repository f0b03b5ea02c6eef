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
#include <memory>
#include <optional>
#include <string>

#include "tviv/geometry/extract.hpp"
#include "tviv/validate/consistency.hpp"

namespace tviv {

class StreamingConsistency {
 public:
  // `context` describes the whole extraction (all its steps); `options` as for
  // validate_interval_volume: facets, orientations, the expected volume, and the slice and TetGen
  // checks at the first and last step (run on the first and last pair, the only ones that reach
  // those steps; those two pairs are kept until finish()).
  StreamingConsistency(const VolumeContext& context, const ValidateOptions& options);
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
