// The bookkeeping cost of each eviction policy of the lazy 4-cube interval cache on the hit path:
// a warm working set that fits (no evictions), so every lookup is a hit and the only difference
// between policies is what a hit records (CLOCK a reference bit, LRU a shared tick, FIFO and
// random nothing). One and two threads. Run:
//   build/bench/bench_table_cache_policy --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include "lazy_cache_lookups.hpp"

namespace tviv {
namespace {

void BM_HitPath(benchmark::State& state) {
  const auto policy = static_cast<CachePolicy>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  // Capacity above the working set: a bounded cache (the policy is active) that never evicts.
  LazyIntervalTable table(make_cube(4), TableKernel::filtered_exact, 2 * bench::kLookupWorkingSet,
                          policy);
  state.SetLabel(to_string(policy));
  bench::run_lazy_cache_lookups(state, table, threads);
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
