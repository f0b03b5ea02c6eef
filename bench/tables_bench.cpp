// Table generation speed: entries/s per table and kernel, one and two threads, bytes per entry;
// and the lazy 4-cube interval cache (hit rate under a capacity). Run:
//   build/bench/bench_tables --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <random>

#include "lazy_cache_lookups.hpp"
#include "tviv/geometry/table_cache.hpp"
#include "tviv/geometry/table_generation.hpp"
#include "tviv/validate/table_checks.hpp"

namespace {

using namespace tviv;

struct TableCase {
  const char* name;
  Polytope (*cell)();
  TableType type;
};

Polytope cube3() { return make_cube(3); }
Polytope cube4() { return make_cube(4); }
Polytope tet_prism() { return make_prism(make_simplex(3)); }

const TableCase kCases[] = {
    {"cube3_interval", cube3, TableType::interval},
    {"cube4_isosurface", cube4, TableType::isosurface},
    {"prism_tet_interval", tet_prism, TableType::interval},
    {"cube4_interval", cube4, TableType::interval},
};

const TableKernel kKernels[] = {TableKernel::filtered_exact, TableKernel::exact,
                                TableKernel::naive_double};

// Entries of random cases (a fixed sample, the same for every kernel and thread count), generated
// with `threads` workers. Failures (the naive kernel can produce a hull facet through a polytope
// vertex) are counted, not fatal.
void BM_GenerateEntries(benchmark::State& state) {
  const TableCase& tc = kCases[state.range(0)];
  const TableKernel kernel = kKernels[state.range(1)];
  const int threads = static_cast<int>(state.range(2));
  const Polytope cell = tc.cell();
  EntryGenerator gen(cell, tc.type, kernel);
  const std::size_t n = tc.type == TableType::interval && cell.vertex_count() == 16 ? 2000 : 4000;
  std::vector<std::uint64_t> codes(n);
  std::mt19937_64 rng(42);
  for (auto& c : codes) c = rng() % gen.case_count();
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  std::atomic<std::uint64_t> bytes{0}, simplices{0}, failures{0};
  for (auto _ : state) {
    bytes = 0;
    simplices = 0;
    failures = 0;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        std::uint64_t b = 0, s = 0, f = 0;
                        for (auto i = r.begin(); i != r.end(); ++i) {
                          try {
                            const TableEntry e = gen.generate(codes[i]);
                            b += entry_bytes(e);
                            s += e.simplex_count();
                          } catch (const std::exception&) {
                            ++f;
                          }
                        }
                        bytes += b;
                        simplices += s;
                        failures += f;
                      });
  }
  state.SetLabel(std::string(tc.name) + "/" + to_string(kernel) + "/t" + std::to_string(threads));
  state.counters["entries/s"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bytes/entry"] = static_cast<double>(bytes.load()) / static_cast<double>(n);
  state.counters["simplices/entry"] = static_cast<double>(simplices.load()) / static_cast<double>(n);
  state.counters["failed"] = static_cast<double>(failures.load());
  // What the kernel breaks: entries that differ from the filtered exact kernel's, and entries
  // the structural validator rejects (outside the timed loop).
  if (kernel != TableKernel::filtered_exact) {
    EntryGenerator reference(cell, tc.type, TableKernel::filtered_exact);
    LookupTable sample;
    sample.type = tc.type;
    sample.polytope = cell;
    std::uint64_t differ = 0;
    std::vector<std::uint64_t> sorted = codes;
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    for (auto c : sorted) {
      TableEntry e;
      try {
        e = gen.generate(c);
      } catch (const std::exception&) {
        ++differ;
        continue;
      }
      if (!(e == reference.generate(c))) ++differ;
      sample.case_codes.push_back(c);
      sample.entries.push_back(std::move(e));
    }
    state.counters["differ_from_epick"] = static_cast<double>(differ);
    state.counters["invalid_entries"] =
        static_cast<double>(validate::check_entries(sample).failures);
  }
}

void GenerateArgs(benchmark::internal::Benchmark* b) {
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 3; ++k)
      for (int t : {1, 2}) {
        if (k != 0 && t == 2) continue;  // thread scaling measured for the default kernel
        b->Args({c, k, t});
      }
}
BENCHMARK(BM_GenerateEntries)->Apply(GenerateArgs)->Unit(benchmark::kMillisecond)->UseRealTime();

// Exactness under stress: the 3-cube interval table on a cell translated by 2^k (coordinates
// offset + {0, 1, 2}). An exact kernel's table is translation-invariant, so every entry must equal
// the untranslated one; the naive double kernel's rounded determinants break that once the
// offset is large. Counts entries that differ (or fail) and entries/s (what exactness costs).
void BM_TranslatedCube3Interval(benchmark::State& state) {
  const TableKernel kernel = kKernels[state.range(0)];
  const int shift = static_cast<int>(state.range(1));
  Polytope cell = make_cube(3);
  for (auto& v : cell.vertices)
    for (auto& x : v) x += 1 << shift;
  const Polytope ref_cell = make_cube(3);
  EntryGenerator gen(cell, TableType::interval, kernel);
  EntryGenerator ref(ref_cell, TableType::interval, TableKernel::filtered_exact);
  const std::uint64_t n = gen.case_count();
  std::vector<TableEntry> out(n);
  std::uint64_t failures = 0;
  for (auto _ : state) {
    failures = 0;
    for (std::uint64_t c = 0; c < n; ++c) {
      try {
        out[c] = gen.generate(c);
      } catch (const std::exception&) {
        ++failures;
        out[c] = TableEntry{};
      }
    }
  }
  std::uint64_t differ = 0;
  for (std::uint64_t c = 0; c < n; ++c) differ += !(out[c] == ref.generate(c));
  state.SetLabel(std::string(to_string(kernel)) + "/offset 2^" + std::to_string(shift));
  state.counters["entries/s"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["differ_from_untranslated"] = static_cast<double>(differ);
  state.counters["failed"] = static_cast<double>(failures);
}
BENCHMARK(BM_TranslatedCube3Interval)
    ->ArgsProduct({{0, 1, 2}, {0, 20, 25}})
    // The naive kernel at 2^26 is left out on purpose: CGAL's triangulation, fed inconsistent
    // rounded predicates, crashes (SIGSEGV) there. The exact kernels still agree:
    ->Args({0, 26})
    ->Args({1, 26})
    ->Args({0, 30})
    ->Unit(benchmark::kMillisecond);

// Lazy 4-cube interval cache: lookups per second once warm (all hits), one and two threads, and
// with a capacity of half the working set (CLOCK eviction, misses regenerate).
void BM_LazyCacheLookups(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const std::uint64_t capacity = static_cast<std::uint64_t>(state.range(1));
  LazyIntervalTable table(make_cube(4), TableKernel::filtered_exact, capacity);
  bench::run_lazy_cache_lookups(state, table, threads);
}
BENCHMARK(BM_LazyCacheLookups)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({2, 256})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
