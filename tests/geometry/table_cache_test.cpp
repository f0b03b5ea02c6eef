// The lazy 4-cube interval cache: concurrent lookups, counters, bounded capacity with eviction.
#include <gtest/gtest.h>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <random>
#include <set>
#include <thread>

#include "tviv/core/error.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/extract.hpp"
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
      if (stream[i] == k) {
        ASSERT_EQ(*got[i], want);
      }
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
  EXPECT_LE(s.entries, 64u);  // the capacity is split exactly over the shards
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

// ---------------------------------------------------------------- eviction policies

constexpr CachePolicy kPolicies[] = {CachePolicy::clock, CachePolicy::lru, CachePolicy::fifo,
                                     CachePolicy::random};

TEST(TableCachePolicy, FactoryPassesCapacityAndPolicyToTheLazyCache) {
  for (CachePolicy p : kPolicies) {
    TableOptions o;
    o.capacity = 24;
    o.policy = p;
    const auto table = make_interval_table(make_cube(4), o);
    const auto* lazy = dynamic_cast<const LazyIntervalTable*>(table.get());
    ASSERT_NE(lazy, nullptr);
    EXPECT_EQ(lazy->policy(), p);
    EXPECT_EQ(lazy->capacity(), 24u);
  }
}

TEST(TableCachePolicy, NamesRoundTripAndUnknownNameIsBadInput) {
  for (CachePolicy p : kPolicies) EXPECT_EQ(parse_cache_policy(to_string(p)), p);
  EXPECT_THROW(parse_cache_policy("mru"), InputError);
  EXPECT_THROW(parse_cache_policy(""), InputError);
}

// Distinct valid case codes (any code below 3^16 is a 4-cube interval case).
std::vector<std::uint64_t> distinct_codes(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::set<std::uint64_t> seen;
  std::vector<std::uint64_t> codes;
  while (codes.size() < n) {
    const std::uint64_t c = rng() % 43046721;
    if (seen.insert(c).second) codes.push_back(c);
  }
  return codes;
}

// Hits and misses of a stream of lookups into `table`.
std::pair<std::uint64_t, std::uint64_t> replay(const LazyIntervalTable& table,
                                               const std::vector<std::uint64_t>& stream) {
  const TableStats before = table.stats();
  for (std::uint64_t c : stream) table.entry(c);
  const TableStats after = table.stats();
  return {after.hits - before.hits, after.misses - before.misses};
}

class TableCachePolicyTest : public ::testing::TestWithParam<CachePolicy> {};

INSTANTIATE_TEST_SUITE_P(AllPolicies, TableCachePolicyTest, ::testing::ValuesIn(kPolicies),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST_P(TableCachePolicyTest, CapacityIsNeverExceeded) {
  const std::vector<std::uint64_t> keys = distinct_codes(60, 5);
  std::mt19937_64 rng(9);
  // Skewed stream: half the lookups go to 6 hot keys, so every policy both hits and evicts.
  std::vector<std::uint64_t> stream(400);
  for (auto& c : stream) c = rng() % 2 ? keys[rng() % 6] : keys[rng() % keys.size()];
  for (std::uint64_t capacity : {1u, 5u, 33u}) {
    LazyIntervalTable table(make_cube(4), TableKernel::filtered_exact, capacity, GetParam());
    EXPECT_EQ(table.policy(), GetParam());
    std::uint64_t most = 0;
    for (std::uint64_t c : stream) {
      table.entry(c);
      most = std::max(most, table.stats().entries);
      ASSERT_LE(table.stats().entries, capacity) << "capacity " << capacity;
    }
    const TableStats s = table.stats();
    EXPECT_EQ(most, capacity) << "a full cache should use all of its capacity";
    EXPECT_GT(s.evictions, 0u);
    EXPECT_GT(s.hits, 0u);
    EXPECT_EQ(s.entries + s.evictions, s.misses);  // one thread: every miss inserts
    EXPECT_EQ(s.hits + s.misses, s.lookups);
  }
}

TEST_P(TableCachePolicyTest, CapacityIsNeverExceededUnderConcurrentLookups) {
  const std::uint64_t capacity = 40;  // two shards
  LazyIntervalTable table(make_cube(4), TableKernel::filtered_exact, capacity, GetParam());
  const std::vector<std::uint64_t> keys = distinct_codes(70, 11);
  std::mt19937_64 rng(13);
  std::vector<std::uint64_t> stream(800);
  for (auto& c : stream) c = keys[rng() % keys.size()];
  std::vector<std::shared_ptr<const TableEntry>> got(stream.size());
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> most{0};
  // Each shard stays within its share under its own lock, so even this unsynchronized sum of
  // the shards' sizes must never exceed the capacity.
  std::thread watcher([&] {
    while (!done.load()) {
      most = std::max(most.load(), table.stats().entries);
      std::this_thread::yield();  // let the writers at the shard locks
    }
  });
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 4);
    tbb::parallel_for(std::size_t{0}, stream.size(), [&](std::size_t i) { got[i] = table.entry(stream[i]); });
  }
  done = true;
  watcher.join();
  EXPECT_LE(most.load(), capacity);
  EXPECT_LE(table.stats().entries, capacity);
  EXPECT_GT(table.stats().evictions, 0u);
  const EntryGenerator gen(make_cube(4), TableType::interval);
  for (std::size_t i = 0; i < stream.size(); i += 41) EXPECT_EQ(*got[i], gen.generate(stream[i]));
}

TEST_P(TableCachePolicyTest, ExtractionIsIdenticalWithAndWithoutEviction) {
  SyntheticOptions so;
  so.dims = {10, 10, 10};
  const TimeSeries series = make_synthetic_series("blobs", so).slice(0, 1);
  ExtractOptions o;
  o.alpha = 20;
  o.beta = 40;
  o.chunk_cells = 64;  // several tasks, so two threads interleave their lookups
  LazyIntervalTable unbounded(make_cube(4), TableKernel::filtered_exact);
  const SimplexMesh4 want = extract_interval_volume(series, ExtractTables{&unbounded, nullptr}, o);
  ASSERT_GT(want.simplices.size(), 100u);
  const std::uint64_t distinct = unbounded.stats().entries;
  for (std::uint64_t capacity : {4u, 64u}) {
    ASSERT_LT(capacity, distinct) << "the bounded cache must have to evict";
    for (int threads : {1, 2}) {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
      LazyIntervalTable bounded(make_cube(4), TableKernel::filtered_exact, capacity, GetParam());
      const SimplexMesh4 got = extract_interval_volume(series, ExtractTables{&bounded, nullptr}, o);
      EXPECT_GT(bounded.stats().evictions, 0u);
      EXPECT_LE(bounded.stats().entries, capacity);
      EXPECT_EQ(got.points, want.points) << "capacity " << capacity << ", " << threads << " threads";
      EXPECT_EQ(got.keys, want.keys);
      EXPECT_EQ(got.values, want.values);
      EXPECT_EQ(got.simplices, want.simplices);
      EXPECT_EQ(got.simplex_cell, want.simplex_cell);
    }
  }
}

TEST_P(TableCachePolicyTest, OneThreadRunsAreRepeatable) {
  const std::vector<std::uint64_t> keys = distinct_codes(40, 17);
  std::mt19937_64 rng(19);
  std::vector<std::uint64_t> stream(300);
  for (auto& c : stream) c = keys[rng() % keys.size()];
  LazyIntervalTable a(make_cube(4), TableKernel::filtered_exact, 20, GetParam());
  LazyIntervalTable b(make_cube(4), TableKernel::filtered_exact, 20, GetParam());
  EXPECT_EQ(replay(a, stream), replay(b, stream));
  EXPECT_EQ(a.snapshot().case_codes, b.snapshot().case_codes);
}

// Capacity 3 is one shard, so the policies act on one list and their choices can be predicted.
// Stream a b c, a again, then d: which of a, b, c does d push out?
std::uint64_t evicted_by_d(CachePolicy policy) {
  const std::vector<std::uint64_t> k = distinct_codes(4, 23);
  LazyIntervalTable table(make_cube(4), TableKernel::filtered_exact, 3, policy);
  replay(table, {k[0], k[1], k[2], k[0], k[3]});
  const std::vector<std::uint64_t> held = table.snapshot().case_codes;
  EXPECT_EQ(held.size(), 3u);
  for (int i = 0; i < 3; ++i)
    if (std::find(held.begin(), held.end(), k[i]) == held.end()) return k[i];
  ADD_FAILURE() << "nothing evicted";
  return 0;
}

TEST(TableCachePolicy, EachPolicyEvictsWhatItsRuleSays) {
  const std::vector<std::uint64_t> k = distinct_codes(4, 23);
  EXPECT_EQ(evicted_by_d(CachePolicy::lru), k[1]);    // b: least recently used
  EXPECT_EQ(evicted_by_d(CachePolicy::fifo), k[0]);   // a: first in, despite its reuse
  EXPECT_EQ(evicted_by_d(CachePolicy::clock), k[1]);  // a has its second chance, b has none
}

TEST(TableCachePolicy, CyclicScanDefeatsLruFifoClockButNotRandom) {
  // The textbook pathology: cycling through capacity + 1 keys, LRU, FIFO and CLOCK always evict
  // the key needed next (no hits after the first pass); random eviction keeps some.
  const std::vector<std::uint64_t> keys = distinct_codes(9, 29);
  std::vector<std::uint64_t> stream;
  for (int pass = 0; pass < 12; ++pass) stream.insert(stream.end(), keys.begin(), keys.end());
  for (CachePolicy p : kPolicies) {
    LazyIntervalTable table(make_cube(4), TableKernel::filtered_exact, 8, p);
    const auto [hits, misses] = replay(table, stream);
    if (p == CachePolicy::random) EXPECT_GT(hits, stream.size() / 10) << to_string(p);
    else EXPECT_EQ(hits, 0u) << to_string(p);
  }
}

TEST(TableCachePolicy, HotKeySurvivesUnderLruAndClockNotFifo) {
  // Every other lookup is one hot key, the rest a cycle of 30 cold keys, capacity 8: recency
  // (LRU) and reference bits (CLOCK) keep the hot key, FIFO evicts it every 8 misses.
  const std::vector<std::uint64_t> keys = distinct_codes(31, 31);
  std::vector<std::uint64_t> stream;
  for (int i = 0; i < 300; ++i) {
    stream.push_back(keys[0]);
    stream.push_back(keys[1 + i % 30]);
  }
  auto hits = [&](CachePolicy p) {
    LazyIntervalTable table(make_cube(4), TableKernel::filtered_exact, 8, p);
    return replay(table, stream).first;
  };
  const std::uint64_t lru = hits(CachePolicy::lru), clock = hits(CachePolicy::clock),
                      fifo = hits(CachePolicy::fifo);
  EXPECT_EQ(lru, 299u);  // the hot key misses once; the cold cycle (30 > 8) never hits
  EXPECT_EQ(clock, 299u);
  EXPECT_LT(fifo, 299u * 9 / 10);
}

}  // namespace
}  // namespace tviv
