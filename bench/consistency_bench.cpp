// The streamed consistency checks of `tviv extract` (facets, orientations, total volume) against
// the extraction they check, in the same run: the facet certificate (the default) and the
// exhaustive per-facet form (--exhaustive-checks), on the synthetic moving blobs.
//
//   bench_consistency --benchmark_counters_tabular=true [--benchmark_filter=...]
//
// Arguments: nodes per axis, steps, form (0: extraction only, 1: certificate, 2: exhaustive,
// 3: the facet certificate without the orientations, 4: the orientations without facets).
// Counters: cells/s of the extraction alone, simplices, extraction and check seconds of the run
// (the checks are timed inside the sink; extraction = wall time minus that), and
// overhead = check seconds / extraction seconds (wall) and overhead_cpu = the same in CPU
// seconds of all threads (steadier on a loaded machine: a parallel loop waiting for a
// descheduled worker costs wall time but no CPU), after one untimed extraction of the series
// that warms the lazy 4-cube table (the same run, so machine load cancels out
// as far as it can). The extraction and the checks both use every core TBB is allowed.
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <memory>
#include <set>

#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "tviv/validate/consistency.hpp"
#include "tviv/validate/consistency_stream.hpp"

namespace {

using namespace tviv;
using Clock = std::chrono::steady_clock;

// CPU seconds of the whole process (every thread): during the sink only the checks run.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

const IntervalTable& cube4() {
  static const auto table = make_interval_table(make_cube(4));
  return *table;
}

void BM_ExtractAndCheck(benchmark::State& state) {
  const auto n = state.range(0);
  const int steps = static_cast<int>(state.range(1));
  const int form = static_cast<int>(state.range(2));
  SyntheticOptions so;
  so.dims = {n, n, n};
  so.steps = steps;
  const TimeSeries series = make_synthetic_series("blobs", so);
  ExtractOptions eo;
  eo.alpha = 20;  // the interval of bench/RESULTS.md's memory runs
  eo.beta = 40;
  const VolumeContext ctx = volume_context(series, 0, series.step_count() - 1, eo.alpha, eo.beta);
  ValidateOptions vo;
  vo.tetgen = false;
  vo.orientations = form != 3;  // form 3: the certificate alone
  vo.facets = form != 4;        // form 4: the orientations (and volume) alone
  // Warm the lazy table with this series first (misses would count as extraction time).
  static std::set<std::pair<std::int64_t, int>> warmed;
  if (warmed.insert({n, steps}).second)
    extract_interval_volume_streaming(series, ExtractTables{&cube4(), nullptr}, eo,
                                      [](const ExtractedPiece&) {});
  double extract_s = 0, check_s = 0, extract_cpu = 0, check_cpu = 0;
  std::uint64_t simplices = 0, cells = 0;
  bool passed = true;
  for (auto _ : state) {
    std::unique_ptr<StreamingConsistency> checks;
    if (form > 0)
      checks = std::make_unique<StreamingConsistency>(ctx, vo,
                                                      FacetCheckForm{&cube4(), form == 2, &series});
    double in_checks = 0, in_checks_cpu = 0;
    ExtractStats st;
    const auto t0 = Clock::now();
    const double c0 = cpu_seconds();
    extract_interval_volume_streaming(
        series, ExtractTables{&cube4(), nullptr}, eo,
        [&](const ExtractedPiece& p) {
          if (!checks) return;
          const auto t = Clock::now();
          const double c = cpu_seconds();
          checks->add(p);
          in_checks += std::chrono::duration<double>(Clock::now() - t).count();
          in_checks_cpu += cpu_seconds() - c;
        },
        &st);
    if (checks) {
      const auto t = Clock::now();
      const double c = cpu_seconds();
      passed = passed && checks->finish().passed();
      in_checks += std::chrono::duration<double>(Clock::now() - t).count();
      in_checks_cpu += cpu_seconds() - c;
    }
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    extract_cpu += cpu_seconds() - c0 - in_checks_cpu;
    check_cpu += in_checks_cpu;
    extract_s += wall - in_checks;
    check_s += in_checks;
    simplices = st.simplices;
    cells = st.cells_visited;
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["extract_s"] = extract_s / it;
  state.counters["check_s"] = check_s / it;
  state.counters["overhead"] = extract_s > 0 ? check_s / extract_s : 0;
  state.counters["overhead_cpu"] = extract_cpu > 0 ? check_cpu / extract_cpu : 0;
  state.counters["cells/s"] = extract_s > 0 ? static_cast<double>(cells) * it / extract_s : 0;
  state.counters["simplices"] = static_cast<double>(simplices);
  state.counters["passed"] = passed;
  const char* labels[] = {"extraction only", "certificate", "exhaustive", "certificate alone",
                          "orientations alone"};
  state.SetLabel(labels[form]);
}

// A short series for iteration and the long one of issue 13 (99 steps of 64^3).
BENCHMARK(BM_ExtractAndCheck)
    ->ArgNames({"n", "steps", "form"})
    ->Args({32, 10, 0})
    ->Args({32, 10, 1})
    ->Args({32, 10, 2})
    ->Args({32, 10, 3})
    ->Args({32, 10, 4})
    ->Args({64, 99, 1})
    ->Args({64, 99, 2})
    ->Args({64, 99, 3})
    ->Args({64, 99, 4})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
