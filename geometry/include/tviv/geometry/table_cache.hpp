#pragma once
// The two IntervalTable implementations behind make_interval_table:
//   PrecomputedIntervalTable: every entry generated up front (3-cube, prisms, simplices);
//   LazyIntervalTable: entries generated on first use into a sharded concurrent cache (the
//     4-cube interval table, 3^16 cases), with an optional capacity (eviction per shard by a
//     CachePolicy: CLOCK, LRU, FIFO or seeded random), counters, and a versioned binary cache
//     file. A bounded cache never holds more than its capacity entries (the capacity is split
//     exactly over the shards; small capacities use fewer shards).
//
// Cache file (little-endian), version 2:
//   "TVIVLUTC" (8 bytes), u32 version = 2, u32 convention = 1 (table_entry.hpp digits and
//   tie rule, table_generation.hpp colex insertion and orientation rules), u8 table type,
//   u8 kernel, u16 0, u64 generator fingerprint (generator_fingerprint; 0 = none; absent in
//   version 1, which is still read), u32 polytope-name length, name bytes, u32 dim, u32 V, u32 E,
//   V*dim i32 coordinates, 2E u32 edge endpoints, u64 entry count, then per entry (codes
//   increasing): u64 case code, u8 simplex_dim, u32 simplex count, codes (u8 each); then a u64
//   FNV-1a checksum of every preceding byte. Every entry's simplex_dim must be the table's (D
//   for interval tables, D - 1 for isosurfaces): extraction takes D + 1 codes per simplex.
#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <unordered_map>
#include <vector>

#include "tviv/geometry/interval_table.hpp"
#include "tviv/geometry/table_generation.hpp"

namespace tviv {

class PrecomputedIntervalTable final : public IntervalTable {
 public:
  explicit PrecomputedIntervalTable(LookupTable table);  // complete interval table
  PrecomputedIntervalTable(const Polytope& cell, TableKernel kernel);
  const Polytope& polytope() const override { return table_.polytope; }
  std::shared_ptr<const TableEntry> entry(std::uint64_t case_code) const override;
  TableStats stats() const override;
  const LookupTable& table() const { return table_; }

 private:
  LookupTable table_;
  std::vector<std::shared_ptr<const TableEntry>> shared_;
  std::uint64_t bytes_ = 0;
  mutable std::atomic<std::uint64_t> lookups_{0};
};

class LazyIntervalTable final : public IntervalTable {
 public:
  // capacity 0 = unbounded (the policy is then unused).
  LazyIntervalTable(const Polytope& cell, TableKernel kernel, std::uint64_t capacity = 0,
                    CachePolicy policy = CachePolicy::clock);
  ~LazyIntervalTable() override;
  const Polytope& polytope() const override;
  std::shared_ptr<const TableEntry> entry(std::uint64_t case_code) const override;
  TableStats stats() const override;
  TableKernel kernel() const;
  std::uint64_t capacity() const;
  CachePolicy policy() const;

  // The entries held now, as a sparse table (codes increasing).
  LookupTable snapshot() const;
  // Writes the cache file (atomically). Returns the number of entries written.
  std::uint64_t save(const std::filesystem::path& file) const;
  // Adds the entries of a cache file (InputError if it is malformed or was made for another
  // polytope, kernel, table type or convention). A cache is trusted only if it is not stale:
  // its fingerprint must equal this build's generator_fingerprint (a version-1 file has none and
  // is refused), and up to 8 of its entries, spread over the file, must equal freshly generated
  // ones. Loaded entries count neither as hits nor misses. Returns the number of entries loaded.
  std::uint64_t load(const std::filesystem::path& file);
  // Inserts entries (e.g. from a sparse .xit); they must belong to this table's cases.
  void insert(std::uint64_t case_code, TableEntry entry);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The cache file format, usable for any LookupTable (complete tables are written with every
// code). `kernel` is recorded and checked on read.
void write_table_cache(const std::filesystem::path& file, const LookupTable& table,
                       TableKernel kernel);
// `fingerprint`, when given, receives the stored generator fingerprint (0: none).
LookupTable read_table_cache(const std::filesystem::path& file, TableKernel* kernel = nullptr,
                             std::uint64_t* fingerprint = nullptr);

// What identifies the generator that made a table's entries: FNV-1a over the convention
// number, table type, kernel and the canonical bytes of the entries of 12 fixed nonempty cases,
// generated now (about 12 entry generations). Two builds whose rules give different entries on
// those cases get different fingerprints; never 0.
std::uint64_t generator_fingerprint(const EntryGenerator& generator);

}  // namespace tviv
