// 4D interval volume extraction: cells/s and 4-simplices/s, cold versus warm table cache,
// distinct cases and hit rate, time split into scan / lookup (with misses) / emit / merge, one and
// two threads, against a bare scan that only computes every cell's case code.
//
//   bench_extract --benchmark_counters_tabular=true
// Data: viscous-fingers steps 1-2 with [20, 40], the combustor density scaled in time (two steps,
// f_k = f (1 + 0.1 k)) with [0.3, 0.5], synthetic blobs (32^3, 3 steps, [20, 40]) and the linear
// field (16^3, [0.8, 1.6]). Real data comes from TVIV_DATA_DIR (default: the configured folder);
// missing data sets are skipped with a message.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>

#include "tviv/core/derived_series.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "tviv/geometry/pipeline.hpp"

namespace {

using namespace tviv;

struct Case {
  std::string name;
  TimeSeries series;  // held in memory, so that file decoding is not timed
  double alpha = 0, beta = 0;
  bool ok = false;
  std::string why;
};

std::filesystem::path data_dir() {
  const char* env = std::getenv("TVIV_DATA_DIR");
  return env ? env : TVIV_DEFAULT_DATA_DIR;
}

TimeSeries in_memory(const TimeSeries& s) {
  std::vector<double> times;
  std::vector<std::vector<double>> fields;
  for (std::size_t k = 0; k < s.step_count(); ++k) {
    times.push_back(s.time(k));
    fields.push_back(s.values(k));
  }
  return make_in_memory_series(s.grid(), times, std::move(fields), s.array_name());
}

const Case& get_case(const std::string& name) {
  static std::map<std::string, Case> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  Case c;
  c.name = name;
  try {
    if (name == "viscous-fingers") {
      const auto csv = data_dir() / "viscous-fingers" / "data.csv";
      if (!std::filesystem::exists(csv)) throw std::runtime_error("no " + csv.string());
      c.series = in_memory(open_series({csv.string()}).slice(0, 1));
      c.alpha = 20;
      c.beta = 40;
    } else if (name == "combustor") {
      const auto dir = data_dir() / "plot3d-combustor";
      if (!std::filesystem::exists(dir / "combq.bin")) throw std::runtime_error("no combustor");
      const TimeSeries steady =
          open_series({(dir / "combxyz.bin").string() + "+" + (dir / "combq.bin").string()});
      c.series = in_memory(scaled_in_time(steady, 2, 0.1));
      c.alpha = 0.3;
      c.beta = 0.5;
    } else if (name == "blobs") {
      SyntheticOptions o;
      o.dims = {32, 32, 32};
      o.steps = 3;
      c.series = in_memory(make_synthetic_series("blobs", o));
      c.alpha = 20;
      c.beta = 40;
    } else if (name == "linear") {
      c.series = in_memory(make_synthetic_series("linear"));
      c.alpha = 0.8;
      c.beta = 1.6;
    }
    c.ok = true;
  } catch (const std::exception& e) {
    c.why = e.what();
  }
  return cache.emplace(name, std::move(c)).first->second;
}

const char* kCases[] = {"viscous-fingers", "combustor", "blobs", "linear"};

// A table warmed by one extraction of the case (kept across benchmark runs).
IntervalTable& warm_table(const Case& c) {
  static std::map<std::string, std::unique_ptr<IntervalTable>> tables;
  auto& t = tables[c.name];
  if (!t) {
    t = make_interval_table(make_cube(4));
    extract_interval_volume(c.series, ExtractTables{t.get(), nullptr},
                            interval_options(c.alpha, c.beta));
  }
  return *t;
}

void set_counters(benchmark::State& state, const ExtractStats& total, int iterations) {
  const double n = iterations;
  state.counters["cells/s"] = benchmark::Counter(double(total.cells_visited), benchmark::Counter::kIsRate);
  state.counters["simplices/s"] = benchmark::Counter(double(total.simplices), benchmark::Counter::kIsRate);
  state.counters["simplices"] = double(total.simplices) / n;
  state.counters["crossed"] = double(total.cells_crossed) / n;
  state.counters["distinct"] = double(total.distinct_cases) / n;
  state.counters["hit_rate"] = total.lookups ? double(total.hits) / double(total.lookups) : 0.0;
  state.counters["misses"] = double(total.misses) / n;
  const double work = total.scan_seconds + total.lookup_seconds + total.emit_seconds + total.merge_seconds;
  if (work > 0) {
    state.counters["scan%"] = 100 * total.scan_seconds / work;
    state.counters["lookup%"] = 100 * (total.lookup_seconds - total.miss_seconds) / work;
    state.counters["miss%"] = 100 * total.miss_seconds / work;
    state.counters["emit%"] = 100 * total.emit_seconds / work;
    state.counters["merge%"] = 100 * total.merge_seconds / work;
  }
}

void accumulate(ExtractStats& a, const ExtractStats& b) {
  a.cells_visited += b.cells_visited;
  a.cells_crossed += b.cells_crossed;
  a.simplices += b.simplices;
  a.distinct_cases += b.distinct_cases;
  a.lookups += b.lookups;
  a.hits += b.hits;
  a.misses += b.misses;
  a.miss_seconds += b.miss_seconds;
  a.scan_seconds += b.scan_seconds;
  a.lookup_seconds += b.lookup_seconds;
  a.emit_seconds += b.emit_seconds;
  a.merge_seconds += b.merge_seconds;
}

// state.range(0): case index; range(1): threads; range(2): 1 = warm cache, 0 = cold (a new
// lazy table every iteration).
void BM_Extract(benchmark::State& state) {
  const Case& c = get_case(kCases[state.range(0)]);
  if (!c.ok) {
    state.SkipWithError(("data set unavailable: " + c.why).c_str());
    return;
  }
  const int threads = static_cast<int>(state.range(1));
  const bool warm = state.range(2) == 1;
  tbb::global_control control(tbb::global_control::max_allowed_parallelism, threads);
  ExtractOptions o = interval_options(c.alpha, c.beta);
  o.count_distinct_cases = true;
  ExtractStats total;
  int iterations = 0;
  IntervalTable* table = warm ? &warm_table(c) : nullptr;
  for (auto _ : state) {
    std::unique_ptr<IntervalTable> cold;
    if (!warm) {
      state.PauseTiming();
      cold = make_interval_table(make_cube(4));
      table = cold.get();
      state.ResumeTiming();
    }
    ExtractStats st;
    auto mesh = extract_interval_volume(c.series, ExtractTables{table, nullptr}, o, &st);
    benchmark::DoNotOptimize(mesh.simplices.data());
    accumulate(total, st);
    ++iterations;
  }
  set_counters(state, total, iterations);
  state.SetLabel(c.name + (warm ? " warm" : " cold") + " threads=" + std::to_string(threads));
}

// The floor: every cell's case code for every step pair, nothing else.
void BM_BareScan(benchmark::State& state) {
  const Case& c = get_case(kCases[state.range(0)]);
  if (!c.ok) {
    state.SkipWithError(("data set unavailable: " + c.why).c_str());
    return;
  }
  const int threads = static_cast<int>(state.range(1));
  tbb::global_control control(tbb::global_control::max_allowed_parallelism, threads);
  std::vector<std::vector<double>> steps;
  for (std::size_t k = 0; k < c.series.step_count(); ++k) steps.push_back(c.series.values(k));
  std::uint64_t cells = 0;
  for (auto _ : state) {
    for (std::size_t k = 0; k + 1 < steps.size(); ++k) {
      auto codes = scan_case_codes(c.series.grid(), steps[k], steps[k + 1], c.alpha, c.beta, threads > 1);
      benchmark::DoNotOptimize(codes.data());
      cells += codes.size();
    }
  }
  state.counters["cells/s"] = benchmark::Counter(double(cells), benchmark::Counter::kIsRate);
  state.SetLabel(c.name + " threads=" + std::to_string(threads));
}

void cases_threads(benchmark::internal::Benchmark* b) {
  for (int c = 0; c < 4; ++c)
    for (int t : {1, 2}) b->Args({c, t});
}

void cases_threads_cache(benchmark::internal::Benchmark* b) {
  for (int c = 0; c < 4; ++c)
    for (int t : {1, 2})
      for (int warm : {0, 1}) b->Args({c, t, warm});
}

BENCHMARK(BM_BareScan)->Apply(cases_threads)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Extract)
    ->Apply(cases_threads_cache)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.5);

}  // namespace

BENCHMARK_MAIN();
