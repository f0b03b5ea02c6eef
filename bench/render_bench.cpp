// Projected-tetrahedra rendering speed: tetrahedra per second at 512^2 and 1024^2 for each variant
// and compositing mode, and the cost of each effect, all in one run so that ratios compare like
// with like. Input: the viscous-fingers steps 1-2, interval [20, 40], extracted and projected
// along t by the geometry stage (about 0.5 M thick tetrahedra of a 64^3 grid); without the data,
// a synthetic swept block (12^3 cubes, 48 general-position 4-simplices per cell).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>

#include "tviv/core/io.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "tviv/geometry/polytope.hpp"
#include "tviv/geometry/project.hpp"

#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/image.hpp"
#include "tviv/render/reference.hpp"
#include "tviv/render/synthetic.hpp"

namespace {

using namespace tviv;
using namespace tviv::render;

const ThickTetMesh& block() {
  static const ThickTetMesh mesh = [] {
    const char* env = std::getenv("TVIV_DATA_DIR");
    const std::filesystem::path csv =
        std::filesystem::path(env ? env : TVIV_DEFAULT_DATA_DIR) / "viscous-fingers/data.csv";
    if (!std::filesystem::exists(csv)) {
      std::fprintf(stderr, "render_bench: %s not found, using the synthetic block\n",
                   csv.string().c_str());
      return synthetic::project_along_t(synthetic::swept_cubes(12, 12, 12, {2, 1, 0}, 0.0, 1.0));
    }
    const TimeSeries series = open_series({csv.string()}).slice(0, 1);
    const auto table = make_interval_table(make_cube(4));
    ExtractTables tables;
    tables.cube4 = table.get();
    ExtractOptions eo;
    eo.alpha = 20;
    eo.beta = 40;
    const SimplexMesh4 simplices = extract_interval_volume(series, tables, eo);
    ProjectOptions po;
    po.spatial_node_count = std::uint64_t(node_count(series.grid()));
    return project_simplices(simplices, po);
  }();
  return mesh;
}

const TriMesh3& block_surface() {
  static const TriMesh3 surface = [] {
    TriMesh3 s = synthetic::boundary_triangles(synthetic::grid_tets(32, 32, 32));
    return s;
  }();
  return surface;
}

GlRenderer& renderer(int size) {
  static std::map<int, std::unique_ptr<GlRenderer>> renderers;
  auto& r = renderers[size];
  if (!r) r = std::make_unique<GlRenderer>(size, size);
  return *r;
}

DrawList volume(PtVariant v, Compositing c) {
  DrawList list;
  list.volumes.push_back({&block(), 0.05, ColorMap::paper({1.0, 2.0})});
  list.variant = v;
  list.compositing = c;
  return list;
}

Camera camera(const DrawList& list, int size, Projection p) {
  std::array<double, 3> lo, hi;
  bounds(list, lo, hi);
  return fit_camera(lo, hi, {0.35, -0.55, -1.0}, p, size, size);
}

void run(benchmark::State& state, const DrawList& list, Projection p) {
  const int size = int(state.range(0));
  GlRenderer& r = renderer(size);
  const Camera cam = camera(list, size, p);
  r.render(list, cam);  // warm-up (shader compilation, first-draw cost)
  PtStats stats, sum;
  for (auto _ : state) {
    ImageF img = r.render(list, cam, &stats);
    benchmark::DoNotOptimize(img.data.data());
    sum.classify_s += stats.classify_s;
    sum.upload_draw_s += stats.upload_draw_s;
    sum.readback_s += stats.readback_s;
  }
  const double n = double(state.iterations());
  state.counters["tets/s"] =
      benchmark::Counter(double(stats.tets) * n, benchmark::Counter::kIsRate);
  state.counters["tris/tet"] = stats.tets ? double(stats.triangles) / double(stats.tets) : 0;
  state.counters["classify_ms"] = 1e3 * sum.classify_s / n;
  state.counters["raster_ms"] = 1e3 * sum.upload_draw_s / n;
  state.counters["readback_ms"] = 1e3 * sum.readback_s / n;
  state.counters["tets"] = double(stats.tets);
}

void BM_Volume(benchmark::State& state, PtVariant v, Compositing c, Projection p) {
  run(state, volume(v, c), p);
}

void BM_VolumeWithSurfaces(benchmark::State& state) {
  DrawList list = volume(PtVariant::exact, Compositing::additive);
  list.surfaces.push_back({&block_surface(), {1, 1, 1}, 0.5});
  run(state, list, Projection::orthographic);
}

// Two volumetric boundary layers over-composited by priority (two passes plus a CPU composite)
// against the same two layers drawn additively in one pass.
void BM_Layers(benchmark::State& state, bool priority_sort) {
  const int size = int(state.range(0));
  GlRenderer& r = renderer(size);
  DrawList a, b;
  a.variant = b.variant = PtVariant::plain;
  a.volumes.push_back({&block(), 0.05, ColorMap::constant({1, 1, 0})});
  b.volumes.push_back({&block(), 0.05, ColorMap::constant({1, 0, 0})});
  const Camera cam = camera(a, size, Projection::orthographic);
  r.render(a, cam);
  for (auto _ : state) {
    if (priority_sort) {
      const float ya[3] = {1, 1, 0}, rb[3] = {1, 0, 0};
      ImageF out = composite_over({tone_map_constant(r.render(b, cam), rb),
                                   tone_map_constant(r.render(a, cam), ya)});
      benchmark::DoNotOptimize(out.data.data());
    } else {
      DrawList both = a;
      both.volumes.push_back(b.volumes[0]);
      ImageF out = tone_map(r.render(both, cam));
      benchmark::DoNotOptimize(out.data.data());
    }
  }
  state.counters["tets/s"] =
      benchmark::Counter(2.0 * double(block().tets.size()) * double(state.iterations()),
                         benchmark::Counter::kIsRate);
}

void BM_Reference(benchmark::State& state) {
  const int size = int(state.range(0));
  const DrawList list = volume(PtVariant::exact, Compositing::additive);
  const Camera cam = camera(list, size, Projection::orthographic);
  for (auto _ : state) {
    ImageF img = render_reference(list, cam);
    benchmark::DoNotOptimize(img.data.data());
  }
  state.counters["tets/s"] = benchmark::Counter(
      double(block().tets.size()) * double(state.iterations()), benchmark::Counter::kIsRate);
}

#define TVIV_VOLUME_BENCH(name, v, c, p)                                             \
  BENCHMARK_CAPTURE(BM_Volume, name, PtVariant::v, Compositing::c, Projection::p) \
      ->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime()

TVIV_VOLUME_BENCH(exact_additive_ortho, exact, additive, orthographic);
TVIV_VOLUME_BENCH(cheap_additive_ortho, cheap, additive, orthographic);
TVIV_VOLUME_BENCH(plain_additive_ortho, plain, additive, orthographic);
TVIV_VOLUME_BENCH(ray_additive_ortho, ray, additive, orthographic);
TVIV_VOLUME_BENCH(exact_maximum_ortho, exact, maximum, orthographic);
TVIV_VOLUME_BENCH(exact_additive_persp, exact, additive, perspective);
TVIV_VOLUME_BENCH(cheap_additive_persp, cheap, additive, perspective);
BENCHMARK(BM_VolumeWithSurfaces)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Layers, priority_sort, true)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Layers, additive_one_pass, false)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Reference)->Arg(512)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
