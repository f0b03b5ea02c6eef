#pragma once
// The two IntervalTable implementations behind make_interval_table:
//   PrecomputedIntervalTable: every entry generated up front (3-cube, prisms, simplices);
//   LazyIntervalTable: entries generated on first use into a sharded concurrent cache (the
//     4-cube interval table, 3^16 cases), with an optional capacity (eviction per shard by a
//     CachePolicy: CLOCK, LRU, FIFO or seeded random), counters, and a versioned binary cache
//     file. A bounded cache never holds more than its capacity entries (the capacity is split
//     exactly over the shards; small capacities use fewer shards).
//
// Cache file (little-endian), version 1:
//   "TVIVLUTC" (8 bytes), u32 version = 1, u32 convention = 1 (table_entry.hpp digits and
//   tie rule, table_generation.hpp colex insertion and orientation rules), u8 table type,
//   u8 kernel, u16 0, u32 polytope-name length, name bytes, u32 dim, u32 V, u32 E,
//   V*dim i32 coordinates, 2E u32 edge endpoints, u64 entry count, then per entry (codes
//   increasing): u64 case code, u8 simplex_dim, u32 simplex count, codes (u8 each); then a u64
//   FNV-1a checksum of every preceding byte.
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
  // polytope, kernel, table type or convention). Loaded entries count neither as hits nor
  // misses. Returns the number of entries loaded.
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
LookupTable read_table_cache(const std::filesystem::path& file, TableKernel* kernel = nullptr);

}  // namespace tviv
