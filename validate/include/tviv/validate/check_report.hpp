#pragma once
// The one report every validator returns: the consistency checks of an extracted volume
// (consistency.hpp), the thickness checks of a projection (thickness.hpp) and the lookup-table
// checks (table_checks.hpp). Each field is documented here once; a check fills the ones it
// measures and leaves the others at their defaults. to_json writes every field under its own
// name, so every check's JSON has the same keys.
#include <cstdint>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace tviv {

struct CheckReport {
  std::string name;             // which check ("facets", "fibre", "entries", ...)
  bool passed = true;           // no checked item failed (a skipped check passes)
  bool skipped = false;         // the check did not run (the reason is in `detail`)
  std::uint64_t checked = 0;    // items examined: simplices, sample points, cells, table entries
  std::uint64_t failures = 0;   // how many of them failed
  std::uint64_t skipped_items = 0;  // items that could not be checked (each check says why)
  std::map<std::string, std::uint64_t> counts;  // named counters (each check lists its own)
  std::string detail;           // one line: what was measured
  std::string worst;            // the worst offender, in words ("" = none)
  std::string worst_kind;       // what worst_index numbers: "simplex", "sample", "cell", "case"
  std::int64_t worst_index = -1;  // the worst offender's number (-1 = none)
  std::int64_t worst_cell = -1;   // its space-time cell, cell + step * cell_count (-1 = none)
  double worst_value = 0.0;     // the worst offender's measured value (error, volume, ...)
  double worst_ratio = 0.0;     // max over items of |error| / bound (passes when <= 1)
  double max_relative_error = 0.0;  // max |error| / |expected| over items with expected != 0
  double fraction = -1.0;       // fraction of simplices inverted (the table quality check);
                                // -1 = not measured

  bool has_worst() const { return worst_index >= 0; }
  // One line: "<name>: PASS|FAIL|SKIP, <checked> checked, <failures> failed", then the
  // skipped items, the inverted fraction, the non-zero counters, the detail and the worst offender
  // ("; worst: case 12: what", "; worst: simplex 7: what").
  std::string summary() const;
};

// Adds `part`, the same check run on one piece of the input (a step pair of a stream), to
// `total`: counts summed, passed and-ed, the worst offender kept from the part with the larger
// worst_ratio (the earlier part on a tie, so the merge is deterministic), its worst_index shifted
// by `index_offset` (the piece's first simplex / sample / cell in the whole). `total` takes the
// part's name and detail when it is still unnamed.
void merge_part(CheckReport& total, const CheckReport& part, std::int64_t index_offset = 0);

// Every field under its own name; a non-finite double is written as null (JSON has no NaN).
nlohmann::json to_json(const CheckReport& report);

}  // namespace tviv
