// The long run of issue 14: a whole series extracted, projected along t and rendered exactly
// (the default ray variant on the geometry-shader path, additive, the paper's colour map over
// every step, 1024^2), one step pair at a time: each pair's tetrahedra are drawn and dropped and
// the pairs' depth images are summed in pair order. Time per stage (extraction with its table
// lookups, projection, render) and per step pair, tetrahedra per second of the render, and the
// process's peak RSS.
//
// Series: a 64^3 synthetic field of 99 steps (`tviv synth NAME --dims 64 64 64 --steps 99`, NAME
// from TVIV_LONG_RUN_FIELD, default marschner-lobb, whose interval volume does not thin out over
// the run as the blobs' does) and the 8 shared viscous-fingers steps (skipped with a message where
// the data are absent). Marschner-Lobb is taken over [0.45, 0.55]: 1.66 M 4-simplices per pair of
// 64^3 (steps 1-3: 3.32 M), 1.5x the density of the 99-step run (111 M); its suggested
// [0.4, 0.6] gives 2.1 M, and [0.47, 0.53] still 1.48 M (the field is mostly thin shells: a
// narrower interval crosses almost as many cells). One iteration each: a 99-step run takes minutes. Peak RSS is the
// process's high-water mark (getrusage): run one case per process (--benchmark_filter) to read it
// for that case alone.
//
//   build/bench/bench_long_run --benchmark_filter='LongRun/marschner-lobb/steps:99/'
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/render/accumulate.hpp"
#include "tviv/render/camera.hpp"
#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/image.hpp"

namespace {

using namespace tviv;
using namespace tviv::render;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;  // kilobytes on Linux
}

// Deliberately never destroyed, as in render_bench: Mesa's exit handlers run before static
// destructors, and a context destroyed after them crashes.
GlRenderer& renderer(int size) {
  static GlRenderer* gl = new GlRenderer(size, size);
  if (gl->width() != size) gl->resize(size, size);
  return *gl;
}

void run(benchmark::State& state, const TimeSeries& series, double alpha, double beta, int size) {
  const GridTables tables = make_grid_tables(series.grid());
  std::vector<double> times;
  for (std::size_t k = 0; k < series.step_count(); ++k) times.push_back(series.time(k));
  const auto box = grid_bounds(series.grid());
  const Camera camera = fit_camera(box[0], box[1], {0.35, -0.55, -1.0}, Projection::orthographic,
                                   size, size);
  GlRenderer& gl = renderer(size);
  for (auto _ : state) {
    double pipeline_s = 0, render_s = 0, project_s = 0;
    std::uint64_t tets = 0, simplices = 0;
    DepthAccumulator sum(size, size);  // pairs summed in pair order, as scenes do
    ImageF pair_image;
    ExtractStats es;
    auto t_pair = Clock::now();
    const auto t0 = Clock::now();
    stream_projection(
        series, tables, interval_options(alpha, beta), projection_options(series.grid()),
        ProjectionKernel::filtered,
        [&](const ProjectedPair& p) {
          pipeline_s += seconds_since(t_pair);
          project_s += p.stats.classify_seconds + p.stats.emit_seconds;
          const auto t_render = Clock::now();
          DrawList list;
          list.variant = PtVariant::ray;
          list.volumes.push_back({&p.tets, 1.0, ColorMap::paper(times)});
          gl.render(list, camera, pair_image);
          sum.add(pair_image);
          render_s += seconds_since(t_render);
          tets += p.tets.tets.size();
          simplices += p.volume->mesh.simplices.size();
          t_pair = Clock::now();
        },
        &es);
    const double total_s = seconds_since(t0);
    const double pairs = double(es.step_pairs ? es.step_pairs : 1);
    state.counters["total_s"] = total_s;
    state.counters["extract_s"] = pipeline_s - project_s;
    state.counters["project_s"] = project_s;
    state.counters["render_s"] = render_s;
    state.counters["s_per_pair"] = total_s / pairs;
    state.counters["M_simplices"] = double(simplices) / 1e6;
    state.counters["M_tets"] = double(tets) / 1e6;
    state.counters["render_Mtets/s"] = render_s > 0 ? double(tets) / 1e6 / render_s : 0;
    state.counters["peak_rss_MB"] = peak_rss_mb();
    benchmark::DoNotOptimize(sum.pieces());
  }
}

void register_all() {
  const char* field_env = std::getenv("TVIV_LONG_RUN_FIELD");
  const std::string field = field_env ? field_env : "marschner-lobb";
  std::array<double, 2> interval{0, 0};
  for (const SyntheticInfo& s : synthetic_fields())
    if (s.name == field) interval = {s.suggested_interval[0], s.suggested_interval[1]};
  if (field == "marschner-lobb") interval = {0.45, 0.55};
  for (int steps : {3, 10, 30, 99}) {
    benchmark::RegisterBenchmark(
        ("LongRun/" + field + "/steps:" + std::to_string(steps)).c_str(),
        [field, steps, interval](benchmark::State& state) {
          SyntheticOptions o;
          o.dims = {64, 64, 64};
          o.steps = steps;
          run(state, make_synthetic_series(field, o), interval[0], interval[1], 1024);
        })
        ->Iterations(1)
        ->Unit(benchmark::kSecond)
        ->UseRealTime();
  }
  benchmark::RegisterBenchmark("LongRun/viscous-fingers/steps:8", [](benchmark::State& state) {
    const char* env = std::getenv("TVIV_DATA_DIR");
    const std::filesystem::path csv =
        std::filesystem::path(env ? env : TVIV_DEFAULT_DATA_DIR) / "viscous-fingers/data.csv";
    if (!std::filesystem::exists(csv)) {
      state.SkipWithError(("viscous fingers absent: " + csv.string()).c_str());
      return;
    }
    run(state, open_series({csv.string()}), 20, 40, 1024);
  })
      ->Iterations(1)
      ->Unit(benchmark::kSecond)
      ->UseRealTime();
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
