// The lazy 4-cube interval cache: concurrent lookups, counters, bounded capacity with eviction.
#include <gtest/gtest.h>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <random>
#include <set>

#include "tviv/core/error.hpp"

#include "tviv/geometry/table_cache.hpp"

namespace tviv {
namespace {

TEST(TableCache, ConcurrentLookupsGiveTheGeneratorsEntries) {
  LazyIntervalTable table(make_cube(4), TableKernel::filtered_exact);
  const EntryGenerator gen(make_cube(4), TableType::interval);
  std::mt19937_64 rng(21);
  std::vector<std::uint64_t> keys(40);
  for (auto& k : keys) k = rng() % gen.case_count();
  std::vector<std::uint64_t> stream(4000);
  for (auto& s : stream) s = keys[rng() % keys.size()];
  std::vector<std::shared_ptr<const TableEntry>> got(stream.size());
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 4);
    tbb::parallel_for(std::size_t{0}, stream.size(), [&](std::size_t i) { got[i] = table.entry(stream[i]); });
  }
  for (auto k : keys) {
    const TableEntry want = gen.generate(k);
    for (std::size_t i = 0; i < stream.size(); ++i)
      if (stream[i] == k) ASSERT_EQ(*got[i], want);
  }
  const TableStats s = table.stats();
  EXPECT_EQ(s.lookups, stream.size());
  EXPECT_EQ(s.hits + s.misses, s.lookups);
  std::set<std::uint64_t> distinct(stream.begin(), stream.end());
  EXPECT_EQ(s.entries, distinct.size());
  EXPECT_GE(s.misses, distinct.size());  // a race may generate an entry twice, never lose one
  EXPECT_GT(s.miss_seconds, 0.0);
}

TEST(TableCache, CapacityEvictsAndKeepsHeldEntriesValid) {
  LazyIntervalTable table(make_cube(4), TableKernel::filtered_exact, 64);
  std::mt19937_64 rng(3);
  std::vector<std::shared_ptr<const TableEntry>> held;
  std::vector<std::uint64_t> codes;
  for (int i = 0; i < 300; ++i) {
    const std::uint64_t c = rng() % 43046721;
    codes.push_back(c);
    held.push_back(table.entry(c));
  }
  const TableStats s = table.stats();
  EXPECT_LE(s.entries, 64u + 64u);  // per-shard rounding: at most one extra per shard
  EXPECT_GT(s.evictions, 0u);
  EXPECT_EQ(s.entries + s.evictions, s.misses);
  // Evicted entries handed out earlier are still valid, and equal to a fresh generation.
  const EntryGenerator gen(make_cube(4), TableType::interval);
  for (int i = 0; i < 300; i += 37) EXPECT_EQ(*held[i], gen.generate(codes[i]));
  // A recently used entry survives a burst of other lookups more often than not (CLOCK).
  std::uint64_t hits_before = table.stats().hits;
  table.entry(codes.back());
  EXPECT_EQ(table.stats().hits, hits_before + 1);
}

TEST(TableCache, OutOfRangeCaseIsBadInput) {
  LazyIntervalTable table(make_cube(4), TableKernel::filtered_exact);
  EXPECT_THROW(table.entry(43046721), InputError);
}

}  // namespace
}  // namespace tviv
