#pragma once
// The interface extraction uses to get interval-volume entries, whatever table backs it: a whole
// precomputed table (3-cube, tetrahedron x time prism) or the lazily generated, concurrently
// cached 4-cube table. Entries follow the conventions of table_entry.hpp; their vertex numbering
// follows the polytope of polytope.hpp.
#include <cstdint>
#include <memory>

#include "tviv/geometry/polytope.hpp"
#include "tviv/geometry/table_entry.hpp"

namespace tviv {

struct TableStats {
  std::uint64_t lookups = 0;
  std::uint64_t hits = 0;
  std::uint64_t misses = 0;
  std::uint64_t entries = 0;       // entries held now
  std::uint64_t bytes = 0;         // bytes held by entries
  std::uint64_t evictions = 0;
  double miss_seconds = 0.0;       // time spent generating entries on misses
};

class IntervalTable {
 public:
  virtual ~IntervalTable() = default;
  virtual const Polytope& polytope() const = 0;
  // The entry of an interval case code (see table_entry.hpp). Thread-safe. The pointer stays
  // valid for as long as the caller holds it, even if a bounded cache evicts the entry.
  virtual std::shared_ptr<const TableEntry> entry(std::uint64_t case_code) const = 0;
  virtual TableStats stats() const = 0;
};

}  // namespace tviv
