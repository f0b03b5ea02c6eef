#pragma once
// The lookup loop shared by the table-cache benchmarks: a 512-case working set generated once
// (warm), then 65,536 lookups drawn from it per iteration, parallel over `threads`, with the
// cache's own counters (lookups/s, hit rate, evictions, bytes per entry) reported.
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <cstdint>
#include <random>
#include <vector>

#include "tviv/geometry/table_cache.hpp"

namespace tviv::bench {

constexpr std::uint64_t kLookupWorkingSet = 512;

inline void run_lazy_cache_lookups(benchmark::State& state, LazyIntervalTable& table, int threads) {
  std::mt19937_64 rng(7);  // fixed: every variant sees the same cases in the same order
  std::vector<std::uint64_t> keys(kLookupWorkingSet);
  for (auto& k : keys) k = rng() % 43046721;  // 3^16 interval cases of the 4-cube
  for (auto k : keys) table.entry(k);         // warm
  std::vector<std::uint64_t> stream(1 << 16);
  for (auto& s : stream) s = keys[rng() % kLookupWorkingSet];
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const TableStats before = table.stats();
  for (auto _ : state) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, stream.size(), 256),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        std::size_t simplices = 0;
                        for (auto i = r.begin(); i != r.end(); ++i)
                          simplices += table.entry(stream[i])->simplex_count();
                        benchmark::DoNotOptimize(simplices);
                      });
  }
  const TableStats after = table.stats();
  state.counters["lookups/s"] = benchmark::Counter(static_cast<double>(stream.size()),
                                                   benchmark::Counter::kIsIterationInvariantRate);
  const double lookups = static_cast<double>(after.lookups - before.lookups);
  state.counters["hit_rate"] = lookups > 0 ? double(after.hits - before.hits) / lookups : 0.0;
  state.counters["evictions"] = static_cast<double>(after.evictions - before.evictions);
  state.counters["bytes/entry"] =
      after.entries ? static_cast<double>(after.bytes) / double(after.entries) : 0.0;
}

}  // namespace tviv::bench
