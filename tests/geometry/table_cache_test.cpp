// The lazy 4-cube interval cache: concurrent lookups, counters, bounded capacity with eviction.
#include <gtest/gtest.h>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <random>
#include <set>
#include <iostream>
#include <thread>

#include "tviv/core/error.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/table_cache.hpp"
#include "../../fuzz/fuzz_table_cache_input.hpp"
#include "test_support.hpp"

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
  EXPECT_EQ(s.misses, distinct.size());  // counted once per entry, whatever the races
  EXPECT_GT(s.miss_seconds, 0.0);
}

// Issue 14, "reports that repeat": threads released together on one cold case all miss it and
// generate it; the report counts one miss (the stored entry) and the others as hits, so the
// same input gives the same report. Before the fix this counted up to 8 misses.
TEST(TableCache, RacingMissesOfOneCaseCountOneMiss) {
  const EntryGenerator gen(make_cube(4), TableType::interval);
  std::uint64_t duplicates = 0;
  for (std::uint64_t code : {std::uint64_t{12345678}, std::uint64_t{20000000}, std::uint64_t{3333333}}) {
    LazyIntervalTable table(make_cube(4), TableKernel::filtered_exact);
    constexpr int kThreads = 8;
    std::atomic<int> ready{0};
    std::vector<std::thread> threads;
    std::vector<std::shared_ptr<const TableEntry>> got(kThreads);
    for (int i = 0; i < kThreads; ++i)
      threads.emplace_back([&, i] {
        ready.fetch_add(1);
        while (ready.load() < kThreads) std::this_thread::yield();
        got[i] = table.entry(code);
      });
    for (auto& t : threads) t.join();
    const TableStats s = table.stats();
    EXPECT_EQ(s.lookups, std::uint64_t(kThreads));
    EXPECT_EQ(s.misses, 1u);
    EXPECT_EQ(s.hits, std::uint64_t(kThreads - 1));
    EXPECT_EQ(s.entries, 1u);
    for (const auto& e : got) EXPECT_EQ(*e, gen.generate(code));
    duplicates += s.duplicates;
  }
  std::cout << "racing generations of one case (not stored): " << duplicates << " over 3 cases\n";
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

// ---------------------------------------------------------------- trusting a cache file (issue 13, item 6)

// A lazy 4-cube cache with a few entries, as a sparse table.
LookupTable warm_snapshot() {
  LazyIntervalTable lazy(make_cube(4), TableKernel::filtered_exact);
  for (std::uint64_t c : {1ull, 4ull, 13ull, 40ull, 121ull, 5000000ull, 21523360ull}) lazy.entry(c);
  return lazy.snapshot();
}

// Loads `file` into a fresh table: the InputError's text, or "" if it loaded.
std::string load_error(const std::filesystem::path& file) {
  LazyIntervalTable table(make_cube(4), TableKernel::filtered_exact);
  try {
    table.load(file);
  } catch (const InputError& e) {
    EXPECT_EQ(table.stats().entries, 0u);  // nothing half-loaded
    return e.what();
  }
  return "";
}

TEST(TableCacheTrust, EntryOfAnotherSimplexDimensionIsRefused) {
  test::TempDir dir;
  LookupTable t = warm_snapshot();
  // Extraction takes five codes per 4-cube simplex; an entry of tetrahedra (four codes each)
  // would be read shifted. 20 codes are 5 tetrahedra of dimension 3 or 4 simplices of dim 4.
  TableEntry& e = t.entries[2];
  ASSERT_GE(e.vertices.size(), 20u);
  e.vertices.resize(20);  // a size both widths divide, so only the dimension is wrong
  e.simplex_dim = 3;
  write_table_cache(dir / "dim.tvc", t, TableKernel::filtered_exact);
  const std::string err = load_error(dir / "dim.tvc");
  EXPECT_NE(err.find("simplex dimension 3, expected 4"), std::string::npos) << err;
  EXPECT_NE(err.find("dim.tvc"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << err;  // one line
}

TEST(TableCacheTrust, StaleEntriesUnderTheSameConventionAreRefused) {
  test::TempDir dir;
  // What an older generator with another orientation rule would have written: every simplex's
  // last two codes swapped, under the same convention number and a valid checksum.
  LookupTable t = warm_snapshot();
  write_table_cache(dir / "fresh.tvc", t, TableKernel::filtered_exact);
  EXPECT_EQ(load_error(dir / "fresh.tvc"), "");
  for (TableEntry& e : t.entries)
    for (std::size_t s = 0; s + 5 <= e.vertices.size(); s += 5) std::swap(e.vertices[s + 3], e.vertices[s + 4]);
  write_table_cache(dir / "stale.tvc", t, TableKernel::filtered_exact);
  const std::string err = load_error(dir / "stale.tvc");
  EXPECT_NE(err.find("stale cache"), std::string::npos) << err;
  EXPECT_NE(err.find("stale.tvc"), std::string::npos) << err;
}

TEST(TableCacheTrust, AnotherGeneratorsFingerprintIsRefused) {
  test::TempDir dir;
  write_table_cache(dir / "fresh.tvc", warm_snapshot(), TableKernel::filtered_exact);
  const EntryGenerator gen(make_cube(4), TableType::interval);
  const std::uint64_t mine = generator_fingerprint(gen);
  EXPECT_NE(mine, 0u);
  EXPECT_EQ(mine, generator_fingerprint(EntryGenerator(make_cube(4), TableType::interval)));
  std::uint64_t stored = 0;
  read_table_cache(dir / "fresh.tvc", nullptr, &stored);
  EXPECT_EQ(stored, mine);
  // The fingerprint depends on the generator: another kernel or polytope gives another one.
  EXPECT_NE(mine, generator_fingerprint(EntryGenerator(make_cube(4), TableType::interval, TableKernel::exact)));
  EXPECT_NE(mine, generator_fingerprint(EntryGenerator(make_cube(3), TableType::interval)));
  // The same file with its fingerprint changed (bytes 20..27, after magic, version, convention,
  // type, kernel, padding) and its checksum fixed up: entries fine, generator unknown.
  std::string bytes = test::read_text(dir / "fresh.tvc");
  bytes[20] ^= 0x01;
  test::write_text(dir / "other.tvc", fuzz::with_cache_checksum(bytes));
  const std::string err = load_error(dir / "other.tvc");
  EXPECT_NE(err.find("another table generator"), std::string::npos) << err;
  // A version-1 file (no fingerprint field) cannot be vouched for either.
  std::string v1 = bytes.substr(0, 20) + bytes.substr(28);
  v1[8] = 1;  // u32 version at byte 8
  test::write_text(dir / "v1.tvc", fuzz::with_cache_checksum(v1));
  EXPECT_NO_THROW(read_table_cache(dir / "v1.tvc"));  // still readable as a table
  const std::string err1 = load_error(dir / "v1.tvc");
  EXPECT_NE(err1.find("version 1"), std::string::npos) << err1;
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
