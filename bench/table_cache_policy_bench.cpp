// The bookkeeping cost of each eviction policy of the lazy 4-cube interval cache on the hit path:
// a warm working set that fits (no evictions), so every lookup is a hit and the only difference
// between policies is what a hit records (CLOCK a reference bit, LRU a shared tick, FIFO and
// random nothing). One and two threads. Run:
//   build/bench/bench_table_cache_policy --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <random>
#include <vector>

#include "tviv/geometry/table_cache.hpp"

namespace tviv {
namespace {

void BM_HitPath(benchmark::State& state) {
  const auto policy = static_cast<CachePolicy>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const std::uint64_t working_set = 512;
  // Capacity above the working set: a bounded cache (the policy is active) that never evicts.
  LazyIntervalTable table(make_cube(4), TableKernel::filtered_exact, 2 * working_set, policy);
  std::mt19937_64 rng(7);
  std::vector<std::uint64_t> keys(working_set);
  for (auto& k : keys) k = rng() % 43046721;
  for (auto k : keys) table.entry(k);  // warm
  std::vector<std::uint64_t> stream(1 << 16);
  for (auto& s : stream) s = keys[rng() % working_set];
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const TableStats before = table.stats();
  for (auto _ : state) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, stream.size(), 256),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        std::size_t simplices = 0;
                        for (auto i = r.begin(); i != r.end(); ++i) simplices += table.entry(stream[i])->simplex_count();
                        benchmark::DoNotOptimize(simplices);
                      });
  }
  const TableStats after = table.stats();
  state.SetLabel(to_string(policy));
  state.counters["lookups/s"] = benchmark::Counter(static_cast<double>(stream.size()),
                                                   benchmark::Counter::kIsIterationInvariantRate);
  const double lookups = static_cast<double>(after.lookups - before.lookups);
  state.counters["hit_rate"] = lookups > 0 ? double(after.hits - before.hits) / lookups : 0.0;
  state.counters["evictions"] = static_cast<double>(after.evictions - before.evictions);
}
BENCHMARK(BM_HitPath)
    ->ArgsProduct({{int(CachePolicy::clock), int(CachePolicy::lru), int(CachePolicy::fifo),
                    int(CachePolicy::random)},
                   {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace tviv
BENCHMARK_MAIN();
