// What exactness costs in projection: nanoseconds per classified 4-simplex and misclassified
// simplices for each classifier (naive double, CGAL's filtered orientation alone, filtered exact
// = stage-A bound then CGAL, filtered exact + structural shortcut, exact constructions) on the stress families and on real data (viscous fingers steps
// 1-2, [20, 40], when the data is present); and the dt error of filtered versus exact
// constructions. Classification runs on one thread so that ns/simplex is a per-simplex cost
// (CPU time; the counter prints with an "s" suffix but its value is nanoseconds).
//
//   build-*/bench/bench_projection --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include "tviv/core/io.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/geometry/project.hpp"
#include "tviv/validate/stress.hpp"

namespace {
using namespace tviv;

struct Workload {
  std::string name;
  SimplexMesh4 mesh;
  ProjectOptions options;
  std::vector<SimplexProjection> reference;  // filtered exact without shortcut (exact signs)
};

// The first `n` simplices of `m` (same points), to keep the slow exact kernel's runs short.
SimplexMesh4 prefix(const SimplexMesh4& m, std::size_t n) {
  SimplexMesh4 out = m;
  if (out.simplices.size() > n) {
    out.simplices.resize(n);
    out.simplex_cell.resize(n);
  }
  return out;
}

std::vector<std::shared_ptr<Workload>> make_workloads() {
  std::vector<std::shared_ptr<Workload>> w;
  auto keep = [&](StressCase c) {
    auto x = std::make_shared<Workload>();
    x->name = c.family;
    x->mesh = std::move(c.mesh);
    x->options = c.options;
    x->options.parallel = false;
    w.push_back(x);
  };
  for (auto& c : make_stress_cases(1, 4))
    if (c.family == "random" || c.family == "lattice-decimal" || c.family == "lattice-1ulp" ||
        c.family == "plate" || c.family == "plate-curvilinear" || c.family == "plate-1ulp" ||
        c.family == "plate-along-xyzt")
      keep(std::move(c));
  for (auto& c : make_extraction_stress_cases(1, 3))
    if (c.family == "extract-isovalue-ties" || c.family == "extract-curvilinear" ||
        c.family == "extract-tetrahedral")
      keep(std::move(c));
  // Real data: viscous fingers steps 1-2 with [20, 40].
  const char* env = std::getenv("TVIV_DATA_DIR");
  const std::filesystem::path dir =
      std::filesystem::path(env ? env : TVIV_DEFAULT_DATA_DIR) / "viscous-fingers";
  const auto f1 = dir / "001_density_001_064_2.0.vti", f2 = dir / "002_density_002_064_2.0.vti";
  if (std::filesystem::exists(f1) && std::filesystem::exists(f2)) {
    const TimeSeries series = open_series({f1.string(), f2.string()}, {}, {1.0, 2.0});
    StressCase c;
    c.family = "viscous-fingers-1-2";
    c.mesh = extract_series(series, 20, 40);
    c.options = projection_options(series.grid());
    keep(std::move(c));
  } else {
    std::cerr << "bench_projection: viscous-fingers data not found under " << dir
              << "; real-data rows skipped\n";
  }
  for (auto& x : w) {
    ProjectOptions full = x->options;
    full.structural_shortcut = false;
    x->reference = classify_simplices<FilteredExactKernel>(x->mesh, full);
  }
  return w;
}

template <class Kernel>
void bm_classify(benchmark::State& state, std::shared_ptr<Workload> w, bool shortcut,
                 std::size_t limit) {
  ProjectOptions o = w->options;
  o.structural_shortcut = shortcut;
  const SimplexMesh4 mesh = limit ? prefix(w->mesh, limit) : w->mesh;
  std::vector<SimplexProjection> result;
  ProjectStats stats;
  for (auto _ : state) {
    result = classify_simplices<Kernel>(mesh, o, &stats);
    benchmark::DoNotOptimize(result.data());
  }
  const double n = static_cast<double>(mesh.simplices.size());
  std::vector<SimplexProjection> ref(w->reference.begin(),
                                     w->reference.begin() + static_cast<std::ptrdiff_t>(result.size()));
  state.counters["simplices"] = n;
  state.counters["ns/simplex"] =
      benchmark::Counter(n * 1e-9, benchmark::Counter::kIsIterationInvariantRate |
                                       benchmark::Counter::kInvert);
  state.counters["misclassified"] = static_cast<double>(count_classification_differences(result, ref));
  state.counters["shortcut%"] = 100.0 * static_cast<double>(stats.shortcut_decided) / n;
  if constexpr (std::is_same_v<Kernel, ExactConstructionsKernel>) {
    // dt error of the filtered kernel's double constructions against exact constructions.
    const auto filtered = classify_simplices<FilteredExactKernel>(mesh, o);
    double worst = 0, worst_rel = 0;
    for (std::size_t s = 0; s < result.size(); ++s) {
      if (result[s].cls == ProjectionClass::flat) continue;
      const double e = std::abs(filtered[s].dt - result[s].dt);
      worst = std::max(worst, e);
      if (result[s].dt != 0) worst_rel = std::max(worst_rel, e / std::abs(result[s].dt));
    }
    state.counters["dt_err_filtered"] = worst;
    state.counters["dt_relerr_filtered"] = worst_rel;
  }
}

void bm_decompose(benchmark::State& state, std::shared_ptr<Workload> w) {
  const ProjectionFrame frame = make_projection_frame(w->options.direction);
  std::size_t tets = 0;
  for (auto _ : state) {
    const ThickTetMesh t = decompose_simplices(w->mesh, frame, w->reference, Decomposition::table2, false);
    tets = t.tets.size();
    benchmark::DoNotOptimize(t.tets.data());
  }
  const double n = static_cast<double>(w->mesh.simplices.size());
  state.counters["ns/simplex"] = benchmark::Counter(
      n * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["tets/simplex"] = static_cast<double>(tets) / n;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  static const auto workloads = make_workloads();
  for (const auto& w : workloads) {
    const std::string p = "classify/" + w->name + "/";
    benchmark::RegisterBenchmark((p + "naive-double").c_str(), bm_classify<NaiveDoubleKernel>, w, false, 0)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((p + "cgal-filtered").c_str(), bm_classify<CgalFilteredKernel>, w, false, 0)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((p + "filtered-exact").c_str(), bm_classify<FilteredExactKernel>, w, false, 0)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((p + "filtered-exact+shortcut").c_str(), bm_classify<FilteredExactKernel>, w,
                                 true, 0)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((p + "exact-constructions").c_str(),
                                 bm_classify<ExactConstructionsKernel>, w, false, 20000)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("decompose/" + w->name).c_str(), bm_decompose, w)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
