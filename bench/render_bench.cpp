// Projected-tetrahedra rendering speed: tetrahedra per second at 512^2 and 1024^2 for each variant
// and compositing mode, and the cost of each effect, all in one run so that ratios compare like
// with like. Input: the viscous-fingers steps 1-2, interval [20, 40], extracted and projected
// along t by the geometry stage (about 0.5 M thick tetrahedra of a 64^3 grid); without the data,
// a synthetic swept block (12^3 cubes, 48 general-position 4-simplices per cell).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <ctime>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <vector>

#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "tviv/geometry/polytope.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/geometry/project.hpp"

#include "tviv/render/auto_tau.hpp"
#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/image.hpp"
#include "tviv/render/reference.hpp"
#include "tviv/render/synthetic.hpp"

namespace {

using namespace tviv;
using namespace tviv::render;

// Viscous fingers from step 1 to step 1 + pairs (or the synthetic block without the data).
ThickTetMesh viscous_fingers(std::size_t pairs) {
  const char* env = std::getenv("TVIV_DATA_DIR");
  const std::filesystem::path csv =
      std::filesystem::path(env ? env : TVIV_DEFAULT_DATA_DIR) / "viscous-fingers/data.csv";
  if (!std::filesystem::exists(csv)) {
    std::fprintf(stderr, "render_bench: %s not found, using the synthetic block\n",
                 csv.string().c_str());
    return synthetic::project_along_t(
        synthetic::swept_cubes(12, 12, 12, {2, 1, 0}, 1.0, 1.0 + double(pairs)));
  }
  const TimeSeries series = open_series({csv.string()}).slice(0, pairs);
  return project_simplices(extract_series(series, 20, 40), projection_options(series.grid()),
                           ProjectionKernel::filtered);
}

const ThickTetMesh& block() {
  static const ThickTetMesh mesh = viscous_fingers(1);
  return mesh;
}

// Stand-in boundary surfaces: the boundary of a 32^3 grid (12,288 triangles) fitted into the
// volume's bounding box, so that the view (and the fragment count of the volume) is unchanged.
const TriMesh3& block_surface() {
  static const TriMesh3 surface = [] {
    TriMesh3 s = synthetic::boundary_triangles(synthetic::grid_tets(32, 32, 32));
    std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const auto& p : block().points)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    for (auto& p : s.points)
      for (int k = 0; k < 3; ++k) p[k] = lo[k] + (hi[k] - lo[k]) * p[k] / 32.0;
    return s;
  }();
  return surface;
}

// CPU time of the whole process (all threads: TBB workers and llvmpipe's rasteriser threads).
// On a loaded machine wall time mostly measures the other processes; CPU time per frame does not.
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// Deliberately never destroyed: Mesa registers its exit handlers when the first context is
// made, after this map exists, so they run before the map's destructor would, and destroying
// contexts after them crashed (SIGSEGV in OSMesaMakeCurrent at exit).
GlRenderer& renderer(int size) {
  static auto* renderers = new std::map<int, GlRenderer*>;
  auto& r = (*renderers)[size];
  if (!r) r = new GlRenderer(size, size);
  return *r;
}

DrawList volume(PtVariant v, Compositing c,
               PtClassification where = DrawList{}.classification) {
  DrawList list;
  list.classification = where;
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

// Total projected area of the tetrahedra in pixels (the number of fragments the rasteriser
// shades, up to edge rules): each tetrahedron's silhouette area is sum |mu_i| / 4, with mu_i the
// doubled signed areas of the four screen triangles. `covering` gets the area the ray variant's
// geometry shader draws: a quadrilateral silhouette is covered by one triangle of 1 + r times
// its area, r = the smaller of min / max |mu| over the ends of each diagonal.
double projected_pixels(const DrawList& list, const Camera& cam, double* covering = nullptr) {
  const glm::dmat4 vp = cam.view_proj();
  double total = 0, cover = 0;
  for (const VolumeItem& item : list.volumes)
    for (const auto& tet : item.mesh->tets) {
      glm::dvec2 s[4];
      for (int i = 0; i < 4; ++i) {
        const auto& q = item.mesh->points[tet[i]];
        const glm::dvec4 c = vp * glm::dvec4(q[0], q[1], q[2], 1.0);
        s[i] = glm::dvec2((c.x / c.w * 0.5 + 0.5) * cam.width, (c.y / c.w * 0.5 + 0.5) * cam.height);
      }
      auto o2 = [](glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
        return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
      };
      const double mu[4] = {o2(s[1], s[2], s[3]), -o2(s[0], s[2], s[3]), o2(s[0], s[1], s[3]),
                            -o2(s[0], s[1], s[2])};
      const double area = (std::abs(mu[0]) + std::abs(mu[1]) + std::abs(mu[2]) + std::abs(mu[3])) / 4.0;
      total += area;
      std::vector<double> pos, neg;
      for (double m : mu) (m > 0 ? pos : neg).push_back(std::abs(m));
      if (pos.size() == 2 && neg.size() == 2) {
        const double r1 = std::min(pos[0], pos[1]) / std::max(pos[0], pos[1]);
        const double r2 = std::min(neg[0], neg[1]) / std::max(neg[0], neg[1]);
        cover += area * (1 + std::min(r1, r2));
      } else {
        cover += area;
      }
    }
  if (covering) *covering = cover;
  return total;
}

void run(benchmark::State& state, const DrawList& list, Projection p) {
  const int size = int(state.range(0));
  GlRenderer& r = renderer(size);
  const Camera cam = camera(list, size, p);
  r.render(list, cam);  // warm-up (shader compilation, first-draw cost)
  PtStats stats, sum;
  ImageF img;  // reused, as an animation would: a fresh 1024^2 image costs ~45 ms of page faults
  r.render(list, cam, img);
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) {
    r.render(list, cam, img, &stats);
    benchmark::DoNotOptimize(img.data.data());
    sum.classify_s += stats.classify_s;
    sum.upload_draw_s += stats.upload_draw_s;
    sum.readback_s += stats.readback_s;
  }
  const double n = double(state.iterations());
  const double cpu_s = (process_cpu_seconds() - cpu0) / n;
  state.counters["cpu_ms"] = 1e3 * cpu_s;
  // Tetrahedra per second of process CPU time: what one fully available core would draw.
  state.counters["tets/cpu_s"] = double(stats.tets) / cpu_s;
  state.counters["tets/s"] =
      benchmark::Counter(double(stats.tets) * n, benchmark::Counter::kIsRate);
  state.counters["tris/tet"] = stats.tets ? double(stats.triangles) / double(stats.tets) : 0;
  state.counters["classify_ms"] = 1e3 * sum.classify_s / n;
  state.counters["raster_ms"] = 1e3 * sum.upload_draw_s / n;
  state.counters["readback_ms"] = 1e3 * sum.readback_s / n;
  state.counters["tets"] = double(stats.tets);
  state.counters["moments"] = stats.moment_pieces;
  double covering = 0;
  const double pixels = projected_pixels(list, cam, &covering);
  state.counters["px/tet"] = stats.tets ? pixels / double(stats.tets) : 0;
  state.counters["cover/px"] = pixels > 0 ? covering / pixels : 0;
  state.counters["Mfrag/cpu_s"] = 1e-6 * pixels / cpu_s;
}

// Argument: image size; size 1 (a 1 x 1 viewport) leaves almost no fragments, so it measures
// classification, vertex / geometry processing and triangle setup alone.
void BM_Volume(benchmark::State& state, PtClassification where, PtVariant v, Compositing c,
               Projection p) {
  run(state, volume(v, c, where), p);
}

// Steps 1-3 with the paper's three-step map (blue, green, red): two linear pieces, so the ray
// variant accumulates four moments (RGBA32F) instead of two.
void BM_ThreeSteps(benchmark::State& state, PtVariant variant) {
  static const ThickTetMesh mesh = viscous_fingers(2);
  DrawList list;
  list.volumes.push_back({&mesh, 0.05, ColorMap::paper({1.0, 2.0, 3.0})});
  list.variant = variant;
  run(state, list, Projection::orthographic);
}

// The paper's map over many steps (knots at the step times, blue -> green -> red): the "blobs"
// synthetic series (24^3 nodes) over `steps` steps, extracted and projected along t through the
// pipeline API, drawn whole with the ray variant. Moments: each tetrahedron of one step pair lies
// in one piece of the map, so the pieces are accumulated as moments, two per pass (one readback
// each); shader: the colour is formed in the shader (DrawList::colour_moments = false).
struct PaperSteps {
  ThickTetMesh mesh;
  std::vector<double> times;
};

// steps > 0: the whole series; steps < 0: only its middle pair (steps -steps / 2 - 1 and
// -steps / 2, 0-based) with the whole series' times, as a streamed render draws it.
const PaperSteps& paper_steps(int steps) {
  static auto* cache = new std::map<int, PaperSteps>;
  auto it = cache->find(steps);
  if (it != cache->end()) return it->second;
  SyntheticOptions options;
  options.dims = {24, 24, 24};
  options.steps = std::abs(steps);
  const TimeSeries series = make_synthetic_series("blobs", options);
  const std::size_t middle = std::size_t(std::abs(steps) / 2);
  const TimeSeries drawn = steps > 0 ? series : series.slice(middle - 1, middle);
  PaperSteps data;
  data.mesh = project_simplices(extract_series(drawn, 20, 40), projection_options(drawn.grid()),
                                ProjectionKernel::filtered);
  for (std::size_t k = 0; k < series.step_count(); ++k) data.times.push_back(series.time(k));
  return cache->emplace(steps, std::move(data)).first->second;
}

// Arguments: image size, steps (negative: the middle pair of that many steps, see paper_steps).
void BM_PaperMapSteps(benchmark::State& state, bool colour_moments) {
  const PaperSteps& data = paper_steps(int(state.range(1)));
  DrawList list;
  list.volumes.push_back({&data.mesh, 0.05, ColorMap::paper(data.times)});
  list.variant = PtVariant::ray;
  list.colour_moments = colour_moments;
  run(state, list, Projection::orthographic);
  const int size = int(state.range(0));
  PtStats stats;
  renderer(size).render(list, camera(list, size, Projection::orthographic), &stats);
  state.counters["passes"] = stats.passes;
  state.counters["shader_tets"] = double(stats.shader_colour_tets);
}

void BM_VolumeWithSurfaces(benchmark::State& state, PtVariant variant) {
  DrawList list = volume(variant, Compositing::additive);
  list.surfaces.push_back({&block_surface(), {1, 1, 1}, 0.5});
  run(state, list, Projection::orthographic);
}

// Two volumetric boundary layers over-composited by priority (two passes plus a CPU composite)
// against the same two layers drawn additively in one pass. Layers have dt = 1: scenes draw them
// with the ray variant (exact length, like plain PT there); plain PT is the other row.
void BM_Layers(benchmark::State& state, bool priority_sort, PtVariant variant) {
  const int size = int(state.range(0));
  GlRenderer& r = renderer(size);
  DrawList a, b;
  a.variant = b.variant = variant;
  a.volumes.push_back({&block(), 0.05, ColorMap::constant({1, 1, 0})});
  b.volumes.push_back({&block(), 0.05, ColorMap::constant({1, 0, 0})});
  const Camera cam = camera(a, size, Projection::orthographic);
  r.render(a, cam);
  const double cpu0 = process_cpu_seconds();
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
  state.counters["cpu_ms"] = 1e3 * (process_cpu_seconds() - cpu0) / double(state.iterations());
}

void BM_Reference(benchmark::State& state) {
  const int size = int(state.range(0));
  const DrawList list = volume(PtVariant::exact, Compositing::additive);
  const Camera cam = camera(list, size, Projection::orthographic);
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) {
    ImageF img = render_reference(list, cam);
    benchmark::DoNotOptimize(img.data.data());
  }
  state.counters["tets/s"] = benchmark::Counter(
      double(block().tets.size()) * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["cpu_ms"] = 1e3 * (process_cpu_seconds() - cpu0) / double(state.iterations());
}

// The "auto" tau rule's cost (a 96 x 96 reference estimate), paid only when a scene asks for it.
// The auto-tau estimate by rule (auto_tau.hpp), on the render benchmark's tetrahedra. Compare
// with the exact render of the same tetrahedra (gs_exact_additive_ortho) in the same run: the
// issue's bound for the rule is 5 % of the render. Counters: tets/s and tau (both rules'
// values, for the within-10 % comparison).
void BM_AutoTau(benchmark::State& state, AutoTauRule rule) {
  const int size = int(state.range(0));
  const DrawList list = volume(PtVariant::exact, Compositing::additive);
  const Camera cam = camera(list, size, Projection::orthographic);
  AutoTauOptions o;
  o.rule = rule;
  double tau = 0;
  for (auto _ : state) {
    tau = auto_tau(block(), cam, o);
    benchmark::DoNotOptimize(tau);
  }
  state.counters["tau"] = tau;
  state.counters["tets/s"] = benchmark::Counter(double(block().tets.size()) * double(state.iterations()),
                                                benchmark::Counter::kIsRate);
}

// One step pair of the long run (bench_long_run, issue 14): Marschner-Lobb 64^3, steps 1-2 of
// 99, interval TVIV_LONG_RUN_INTERVAL (default [0.497, 0.503], 4.18 M tetrahedra), the paper's
// map over the 99 steps, ray variant, orthographic, as bench_long_run draws each pair. Projected
// once (TVIV_TABLE_CACHE: a seeded 4-cube table, else the first run generates about 11 k
// entries), then drawn per iteration with each classification: the same-run ratio of the render
// alone. Argument: image size.
struct LongRunPair {
  ThickTetMesh mesh;
  std::vector<double> times;
  std::array<double, 3> lo, hi;
};
const LongRunPair& long_run_pair() {
  static const LongRunPair* pair = [] {
    auto* data = new LongRunPair;
    SyntheticOptions o;
    o.dims = {64, 64, 64};
    o.steps = 99;
    const TimeSeries series = make_synthetic_series("marschner-lobb", o);
    double alpha = 0.497, beta = 0.503;
    if (const char* iv = std::getenv("TVIV_LONG_RUN_INTERVAL"))
      std::sscanf(iv, "%lf %lf", &alpha, &beta);
    TableOptions options;
    if (const char* cache = std::getenv("TVIV_TABLE_CACHE")) options.cache_file = cache;
    const GridTables tables = make_grid_tables(series.grid(), options);
    const TimeSeries pair_series = series.slice(0, 1);
    ExtractStats es;
    stream_projection(pair_series, tables, interval_options(alpha, beta),
                      projection_options(series.grid()), ProjectionKernel::filtered,
                      [&](ProjectedPair& p) { data->mesh = std::move(p.tets); }, &es);
    for (std::size_t k = 0; k < series.step_count(); ++k) data->times.push_back(series.time(k));
    const auto box = grid_bounds(series.grid());
    data->lo = box[0];
    data->hi = box[1];
    return data;
  }();
  return *pair;
}

// What one primitive per 4-simplex would shade (issue 14, candidate (c) of session 8): the
// tetrahedra of one simplex (tet_source) tile the simplex's 3D hull, so a primitive over the
// hull's silhouette (the 2D convex hull of its points) would shade each of its pixels once. Areas
// in pixels, summed over the pair: `tet_px` the tetrahedra's silhouettes (what PT shades, less the
// covering triangles' excess), `hull_px` the simplices' silhouettes; `hull_tris` the triangles of
// a fan over each hull polygon; `contiguous` 1 if every simplex's tetrahedra are adjacent in the
// mesh.
struct SimplexHullCounts {
  double tet_px = 0, hull_px = 0, simplices = 0, hull_tris = 0, max_tets = 0, contiguous = 1;
};
SimplexHullCounts simplex_hull_counts(const ThickTetMesh& mesh, const Camera& cam) {
  const glm::dmat4 vp = cam.view_proj();
  std::vector<glm::dvec2> s(mesh.points.size());
  for (std::size_t i = 0; i < mesh.points.size(); ++i) {
    const auto& q = mesh.points[i];
    const glm::dvec4 c = vp * glm::dvec4(q[0] + mesh.origin[0], q[1] + mesh.origin[1], q[2] + mesh.origin[2], 1.0);
    s[i] = glm::dvec2((c.x / c.w * 0.5 + 0.5) * cam.width, (c.y / c.w * 0.5 + 0.5) * cam.height);
  }
  auto cross = [](glm::dvec2 o, glm::dvec2 a, glm::dvec2 b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  SimplexHullCounts n;
  std::vector<std::uint32_t> seen_source;
  std::size_t i = 0;
  std::vector<std::uint32_t> last_start(0);
  std::map<std::uint32_t, std::size_t> started;
  while (i < mesh.tets.size()) {
    std::size_t j = i;
    std::vector<std::uint32_t> pts;
    while (j < mesh.tets.size() && mesh.tet_source[j] == mesh.tet_source[i]) {
      const auto& tet = mesh.tets[j];
      const double mu = std::abs(cross(s[tet[1]], s[tet[2]], s[tet[3]])) + std::abs(cross(s[tet[0]], s[tet[2]], s[tet[3]])) +
                        std::abs(cross(s[tet[0]], s[tet[1]], s[tet[3]])) + std::abs(cross(s[tet[0]], s[tet[1]], s[tet[2]]));
      n.tet_px += mu / 4;
      for (auto v : tet) pts.push_back(v);
      ++j;
    }
    if (!started.emplace(mesh.tet_source[i], i).second) n.contiguous = 0;
    n.max_tets = std::max(n.max_tets, double(j - i));
    std::sort(pts.begin(), pts.end());
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    std::vector<glm::dvec2> p;
    for (auto v : pts) p.push_back(s[v]);
    std::sort(p.begin(), p.end(), [](glm::dvec2 a, glm::dvec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    std::vector<glm::dvec2> h(2 * p.size());
    std::size_t k = 0;
    for (std::size_t q = 0; q < p.size(); ++q) {
      while (k >= 2 && cross(h[k - 2], h[k - 1], p[q]) <= 0) --k;
      h[k++] = p[q];
    }
    for (std::size_t q = p.size() - 1, t = k + 1; q-- > 0;) {
      while (k >= t && cross(h[k - 2], h[k - 1], p[q]) <= 0) --k;
      h[k++] = p[q];
    }
    const std::size_t hull = k > 1 ? k - 1 : 0;
    double area = 0;
    for (std::size_t q = 1; q + 1 < hull; ++q) area += cross(h[0], h[q], h[q + 1]) / 2;
    n.hull_px += area;
    n.hull_tris += hull >= 3 ? double(hull - 2) : 0;
    n.simplices += 1;
    i = j;
  }
  return n;
}

void BM_LongRunPair(benchmark::State& state, PtClassification where) {
  const LongRunPair& data = long_run_pair();
  DrawList list;
  list.variant = PtVariant::ray;
  list.classification = where;
  list.volumes.push_back({&data.mesh, 1.0, ColorMap::paper(data.times)});
  const int size = int(state.range(0));
  GlRenderer& r = renderer(size);
  const Camera cam = fit_camera(data.lo, data.hi, {0.35, -0.55, -1.0}, Projection::orthographic,
                                size, size);
  ImageF img;
  r.render(list, cam, img);  // warm-up
  PtStats stats, sum;
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) {
    r.render(list, cam, img, &stats);
    benchmark::DoNotOptimize(img.data.data());
    sum.classify_s += stats.classify_s;
    sum.upload_draw_s += stats.upload_draw_s;
    sum.readback_s += stats.readback_s;
  }
  const double n = double(state.iterations());
  const double cpu_s = (process_cpu_seconds() - cpu0) / n;
  state.counters["cpu_s"] = cpu_s;
  state.counters["tets/cpu_s"] = double(stats.tets) / cpu_s;
  state.counters["tets/s"] = benchmark::Counter(double(stats.tets) * n, benchmark::Counter::kIsRate);
  state.counters["classify_ms"] = 1e3 * sum.classify_s / n;
  state.counters["raster_ms"] = 1e3 * sum.upload_draw_s / n;
  state.counters["readback_ms"] = 1e3 * sum.readback_s / n;
  state.counters["tets"] = double(stats.tets);
  state.counters["tris/tet"] = double(stats.triangles) / double(stats.tets);
  if (std::getenv("TVIV_SIMPLEX_HULLS")) {
    const SimplexHullCounts h = simplex_hull_counts(data.mesh, cam);
    state.counters["simplices"] = h.simplices;
    state.counters["tets/simplex_max"] = h.max_tets;
    state.counters["contiguous"] = h.contiguous;
    state.counters["tet_px/hull_px"] = h.tet_px / h.hull_px;
    state.counters["hull_px/simplex"] = h.hull_px / h.simplices;
    state.counters["hull_tris/simplex"] = h.hull_tris / h.simplices;
  }
}

BENCHMARK_CAPTURE(BM_LongRunPair, gs, PtClassification::geometry_shader)->Arg(1)->Arg(1024)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_LongRunPair, cpu_covering, PtClassification::cpu_covering)->Arg(1)->Arg(1024)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_LongRunPair, cpu, PtClassification::cpu)->Arg(1024)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

#define TVIV_VOLUME_BENCH(name, w, v, c, p)                                                  \
  BENCHMARK_CAPTURE(BM_Volume, name, PtClassification::w, PtVariant::v, Compositing::c,      \
                    Projection::p)                                                           \
      ->Arg(1)->Arg(512)->Arg(1024)->Iterations(2)->Unit(benchmark::kMillisecond)->UseRealTime()

TVIV_VOLUME_BENCH(cpu_exact_additive_ortho, cpu, exact, additive, orthographic);
TVIV_VOLUME_BENCH(gs_exact_additive_ortho, geometry_shader, exact, additive, orthographic);
TVIV_VOLUME_BENCH(cpu_cheap_additive_ortho, cpu, cheap, additive, orthographic);
TVIV_VOLUME_BENCH(gs_cheap_additive_ortho, geometry_shader, cheap, additive, orthographic);
TVIV_VOLUME_BENCH(cpu_plain_additive_ortho, cpu, plain, additive, orthographic);
TVIV_VOLUME_BENCH(gs_plain_additive_ortho, geometry_shader, plain, additive, orthographic);
TVIV_VOLUME_BENCH(cpu_ray_additive_ortho, cpu, ray, additive, orthographic);
TVIV_VOLUME_BENCH(gs_ray_additive_ortho, geometry_shader, ray, additive, orthographic);
TVIV_VOLUME_BENCH(cpu_exact_maximum_ortho, cpu, exact, maximum, orthographic);
TVIV_VOLUME_BENCH(gs_exact_maximum_ortho, geometry_shader, exact, maximum, orthographic);
TVIV_VOLUME_BENCH(cpu_exact_additive_persp, cpu, exact, additive, perspective);
TVIV_VOLUME_BENCH(gs_exact_additive_persp, geometry_shader, exact, additive, perspective);
TVIV_VOLUME_BENCH(cpu_cheap_additive_persp, cpu, cheap, additive, perspective);
TVIV_VOLUME_BENCH(gs_cheap_additive_persp, geometry_shader, cheap, additive, perspective);
BENCHMARK_CAPTURE(BM_ThreeSteps, ray, PtVariant::ray)->Arg(512)->Arg(1024)->Iterations(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ThreeSteps, exact, PtVariant::exact)->Arg(512)->Arg(1024)->Iterations(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_VolumeWithSurfaces, exact, PtVariant::exact)->Arg(512)->Arg(1024)->Iterations(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_VolumeWithSurfaces, ray, PtVariant::ray)->Arg(512)->Arg(1024)->Iterations(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Layers, priority_sort_ray, true, PtVariant::ray)->Arg(512)->Arg(1024)->Iterations(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Layers, priority_sort_plain, true, PtVariant::plain)->Arg(512)->Arg(1024)->Iterations(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Layers, additive_one_pass_ray, false, PtVariant::ray)->Arg(512)->Arg(1024)->Iterations(2)->Unit(benchmark::kMillisecond)->UseRealTime();
// Moments and colour in the shader alternate per step count, so each ratio is from one stretch
// of the run.
BENCHMARK_CAPTURE(BM_PaperMapSteps, moments, true)->ArgsProduct({{512}, {2}})->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PaperMapSteps, shader, false)->ArgsProduct({{512}, {2}})->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PaperMapSteps, moments, true)->ArgsProduct({{512}, {3}})->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PaperMapSteps, shader, false)->ArgsProduct({{512}, {3}})->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PaperMapSteps, moments, true)->ArgsProduct({{512}, {10}})->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PaperMapSteps, shader, false)->ArgsProduct({{512}, {10}})->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PaperMapSteps, moments, true)->ArgsProduct({{512}, {20}})->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PaperMapSteps, shader, false)->ArgsProduct({{512}, {20}})->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PaperMapSteps, moments, true)->ArgsProduct({{512}, {-20}})->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PaperMapSteps, shader, false)->ArgsProduct({{512}, {-20}})->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Reference)->Arg(512)->Arg(1024)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_AutoTau, splat, AutoTauRule::splat)->Arg(1024)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_AutoTau, reference, AutoTauRule::reference)->Arg(1024)->Iterations(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
