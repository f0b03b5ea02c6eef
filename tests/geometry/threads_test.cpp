// Concurrency tests written for ThreadSanitizer (scripts/sanitize-tests.sh, tsan pass): the
// threads are std::threads, whose creation and join TSan sees, so any report here is a race in
// tviv's own code (the shared table cache's locks, counters and eviction, or hidden shared state
// in extraction or projection). The TBB-parallel determinism tests (extract_volume_test,
// project_classify_test) check the same code at 1 and 2 TBB threads in the Release run, but TSan
// cannot judge them: libtbb.so is not instrumented, so every handoff of TBB's scheduler looks
// like a race to TSan (bench/RESULTS.md, CI section).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <string>
#include <random>
#include <thread>
#include <vector>

#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/extract_io.hpp"
#include "tviv/geometry/project.hpp"
#include "tviv/geometry/table_cache.hpp"
#include "volume_fixtures.hpp"

namespace tviv {
namespace {

constexpr int kThreads = 8;

template <class Work>
void run_threads(int n, Work work) {
  std::vector<std::thread> threads;
  for (int i = 0; i < n; ++i) threads.emplace_back(work, i);
  for (auto& t : threads) t.join();
}

struct CacheCase {
  std::uint64_t capacity;
  CachePolicy policy;
};

// Eight threads look up one stream of cases each in one lazy cache, small enough to evict
// (24 entries for 48 distinct cases) or unbounded; every answer must be the generator's entry.
TEST(Threads, ManyThreadsShareOneLazyCache) {
  const EntryGenerator gen(make_cube(4), TableType::interval);
  std::mt19937_64 rng(8);
  std::vector<std::uint64_t> keys(48);
  for (auto& k : keys) k = rng() % gen.case_count();
  std::vector<TableEntry> want;
  for (auto k : keys) want.push_back(gen.generate(k));
  constexpr int kLookups = 150;
  for (const CacheCase c : {CacheCase{0, CachePolicy::clock}, CacheCase{24, CachePolicy::clock},
                            CacheCase{24, CachePolicy::lru}, CacheCase{24, CachePolicy::fifo},
                            CacheCase{24, CachePolicy::random}}) {
    SCOPED_TRACE("capacity " + std::to_string(c.capacity) + " policy " +
                 std::string(to_string(c.policy)));
    LazyIntervalTable table(make_cube(4), TableKernel::filtered_exact, c.capacity, c.policy);
    std::atomic<int> wrong{0};
    run_threads(kThreads, [&](int id) {
      std::mt19937_64 pick(100 + id);
      for (int i = 0; i < kLookups; ++i) {
        const std::size_t j = pick() % keys.size();
        if (!(*table.entry(keys[j]) == want[j])) ++wrong;
      }
    });
    EXPECT_EQ(wrong.load(), 0);
    const TableStats s = table.stats();
    EXPECT_EQ(s.lookups, std::uint64_t{kThreads} * kLookups);
    EXPECT_EQ(s.hits + s.misses, s.lookups);
    if (c.capacity > 0) {
      EXPECT_LE(s.entries, c.capacity);
      EXPECT_GT(s.evictions, 0u);
    } else {
      EXPECT_EQ(s.entries, keys.size());
    }
  }
}

// Four extractions at once (each serial inside) sharing one lazy cache, as concurrent commands
// of one process would: each output must be bit-identical to a run on its own.
TEST(Threads, ConcurrentExtractionsSharingOneCacheMatchASerialRun) {
  const RegularGrid g = test::box(6);
  const auto s = test::series_of(g, {0.0, 0.5, 1.0}, [](const Vec3& p, double t) {
    return std::sin(6 * p[0] + t) * std::cos(5 * p[1]) + p[2];
  });
  ExtractOptions o;
  o.alpha = 0.1;
  o.beta = 0.8;
  o.parallel = false;
  const LazyIntervalTable alone(make_cube(4), TableKernel::filtered_exact);
  const SimplexMesh4 want = extract_interval_volume(s, ExtractTables{&alone, nullptr}, o);
  ASSERT_GT(want.simplices.size(), 0u);
  for (const std::uint64_t capacity : {std::uint64_t{0}, std::uint64_t{32}}) {
    SCOPED_TRACE("capacity " + std::to_string(capacity));
    const LazyIntervalTable shared(make_cube(4), TableKernel::filtered_exact, capacity);
    std::vector<SimplexMesh4> got(4);
    run_threads(4, [&](int id) {
      got[static_cast<std::size_t>(id)] = extract_interval_volume(s, ExtractTables{&shared, nullptr}, o);
    });
    for (const auto& m : got) EXPECT_TRUE(identical(m, want));
  }
}

// Four projections of one const mesh at once (each serial inside): no hidden shared state, so
// each output equals a run on its own.
TEST(Threads, ConcurrentProjectionsMatchASerialRun) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SimplexMesh4 m;
  for (int i = 0; i < 400; ++i) {
    m.points.push_back({u(rng), u(rng), u(rng), u(rng)});
    m.keys.push_back({static_cast<SpaceTimeNode>(i), static_cast<SpaceTimeNode>(i), 0});
    m.values.push_back(0);
  }
  std::uniform_int_distribution<std::uint32_t> pick(0, 399);
  for (int s = 0; s < 4000; ++s) {
    m.simplices.push_back({pick(rng), pick(rng), pick(rng), pick(rng), pick(rng)});
    m.simplex_cell.push_back(static_cast<std::uint64_t>(s));
  }
  ProjectOptions serial;
  serial.parallel = false;
  const ThickTetMesh want = project_simplices(m, serial);
  ASSERT_GT(want.tets.size(), 0u);
  std::vector<ThickTetMesh> got(4);
  run_threads(4, [&](int id) { got[static_cast<std::size_t>(id)] = project_simplices(m, serial); });
  for (const auto& b : got) {
    EXPECT_EQ(b.points, want.points);
    EXPECT_EQ(b.t, want.t);
    EXPECT_EQ(b.dt, want.dt);
    EXPECT_EQ(b.tets, want.tets);
    EXPECT_EQ(b.tet_class, want.tet_class);
    EXPECT_EQ(b.tet_source, want.tet_source);
  }
}

}  // namespace
}  // namespace tviv
