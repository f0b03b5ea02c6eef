#pragma once
// The interface extraction uses to get interval-volume entries, whatever table backs it: a whole
// precomputed table (3-cube, tetrahedron x time prism) or the lazily generated, concurrently
// cached 4-cube table. Entries follow the conventions of table_entry.hpp; their vertex numbering
// follows the polytope of polytope.hpp.
#include <cstdint>
#include <memory>
#include <string>

#include "tviv/geometry/polytope.hpp"
#include "tviv/geometry/table_entry.hpp"

namespace tviv {

// Counters of a table's lookups. lookups = hits + misses. A miss is counted once per entry the
// cache takes in: when two threads miss the same case at once and both generate it, the one
// whose entry is stored counts the miss and the other a hit (its generation counted in
// duplicates and in miss_seconds), so with an unbounded cache misses is the number of distinct
// cases met, the same at any thread count and from run to run.
struct TableStats {
  std::uint64_t lookups = 0;
  std::uint64_t hits = 0;
  std::uint64_t misses = 0;
  std::uint64_t duplicates = 0;    // entries generated again by a racing thread (not stored)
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

// The number kernel the convex hulls are computed with (see table_generation.hpp).
enum class TableKernel : std::uint8_t {
  filtered_exact = 0,  // CGAL Epick_d: double with exact fallback; the default
  exact = 1,           // CGAL Epeck_d: lazy exact numbers, for comparison
  naive_double = 2,    // plain double, no filter: a baseline that can be wrong on degeneracies
};

// Which entry a bounded lazy cache evicts when a shard is full (table_cache.hpp). Every policy
// gives the same extraction output; they differ only in hit rate and bookkeeping cost.
enum class CachePolicy : std::uint8_t {
  clock = 0,   // CLOCK second chance: a reference bit per entry, a hand sweeping a ring
  lru = 1,     // least recently used: a use tick per entry, the oldest tick is evicted
  fifo = 2,    // first in, first out: the ring without reference bits
  random = 3,  // a uniformly random held entry, from a fixed-seed generator per shard
};
const char* to_string(CachePolicy policy);
// "clock", "lru", "fifo", "random"; InputError otherwise.
CachePolicy parse_cache_policy(const std::string& name);

struct TableOptions {
  TableKernel kernel = TableKernel::filtered_exact;
  // Tables with at most this many cases are generated whole (in parallel) when made; larger
  // ones (the 4-cube interval table, 3^16 cases) are generated entry by entry on first use into
  // a concurrent cache.
  std::uint64_t max_whole_cases = 1u << 20;
  // Lazy cache only: the most entries held at once (0 = unbounded); beyond it entries are
  // evicted (per shard, by `policy`).
  std::uint64_t capacity = 0;
  CachePolicy policy = CachePolicy::clock;
  // Lazy cache only: if not empty and the file exists, the cache starts warm from it (the file
  // must match polytope, kernel and convention; see lazy_interval_table.hpp).
  std::string cache_file;
};

// The interval-volume table of `cell` (any polytope of polytope.hpp: make_cube(3),
// make_cube(4), make_prism(make_simplex(3)), ...): a whole table or a lazy cache, per `options`.
std::unique_ptr<IntervalTable> make_interval_table(const Polytope& cell,
                                                   const TableOptions& options = {});

}  // namespace tviv
