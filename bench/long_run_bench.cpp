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
// overlap:1 extracts and projects the next pair on a second thread while this one draws (depth 1;
// no gain on two cores, bench/RESULTS.md session 7). Environment: TVIV_LONG_RUN_INTERVAL="a b"
// (the density: [0.497, 0.503], 1.24 M simplices per pair), TVIV_TABLE_CACHE (a seeded
// 4-cube table), TVIV_LONG_RUN_MMAP_THRESHOLD, TVIV_LONG_RUN_CLASSIFICATION (geometry_shader or
// cpu_covering), and the diagnostics TVIV_LONG_RUN_RSS_TRACE (RSS
// around each pair's draw) and TVIV_LONG_RUN_TET_STATS (pixel centres the tetrahedra cover).
//
// LongRunStream (the stream of pairs extracted, or extracted and projected, without the
// renderer: CPU seconds per pair) and LongRunProject (the projection of 3 held pairs into fresh
// or reused buffers: CPU ns per simplex) measure the CPU side before the renderer.
//
//   build/bench/bench_long_run --benchmark_filter='LongRun/marschner-lobb/steps:99/overlap:0'
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <array>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/geometry/table_cache.hpp"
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

double current_rss_mb() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return double(resident) * 4096.0 / (1024.0 * 1024.0);
}

// User and system CPU seconds of the whole process so far (every thread).
std::array<double, 2> cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto sec = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
  return {sec(u.ru_utime), sec(u.ru_stime)};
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

struct TetCounts { double sil_area = 0, cover_area = 0; std::uint64_t quads = 0; std::uint64_t n = 0, zero_dt = 0, bbox_empty = 0, sil_empty = 0, centres = 0; } g_counts;
void tet_stats(const ThickTetMesh& m, const Camera& cam) {
  const glm::dmat4 vp = cam.view_proj();
  std::vector<glm::dvec2> s(m.points.size());
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    auto w = world_position(m.origin, m.points[i]);
    glm::dvec4 c = vp * glm::dvec4(w[0], w[1], w[2], 1.0);
    s[i] = {(c.x / c.w + 1) * 0.5 * cam.width, (c.y / c.w + 1) * 0.5 * cam.height};
  }
  auto orient = [](glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); };
  for (const auto& tet : m.tets) {
    ++g_counts.n;
    bool zdt = true;
    double x0 = 1e30, x1 = -1e30, y0 = 1e30, y1 = -1e30;
    for (auto v : tet) { zdt &= m.dt[v] == 0; x0 = std::min(x0, s[v].x); x1 = std::max(x1, s[v].x); y0 = std::min(y0, s[v].y); y1 = std::max(y1, s[v].y); }
    if (zdt) { ++g_counts.zero_dt; continue; }
    {
      double mu[4];
      glm::dvec2 q[4] = {s[tet[0]], s[tet[1]], s[tet[2]], s[tet[3]]};
      mu[0] = orient(q[1], q[2], q[3]); mu[1] = -orient(q[0], q[2], q[3]);
      mu[2] = orient(q[0], q[1], q[3]); mu[3] = -orient(q[0], q[1], q[2]);
      int np = 0, nn = 0;
      for (double m : mu) { np += m > 0; nn += m < 0; }
      double total = 0;
      for (double m : mu) total += std::abs(m);
      const double sil = 0.25 * total;  // sum |mu| = twice the hull area twice over
      g_counts.sil_area += sil;
      if (np == 2 && nn == 2) {
        int a = -1, b = -1, c = -1, d = -1;
        for (int k = 0; k < 4; ++k) { if (mu[k] > 0) { if (a < 0) a = k; else b = k; } else { if (c < 0) c = k; else d = k; } }
        double ra = std::abs(mu[a]), rb = std::abs(mu[b]), rc = std::abs(mu[c]), rd = std::abs(mu[d]);
        double r1 = std::min(ra, rb) / std::max(ra, rb), r2 = std::min(rc, rd) / std::max(rc, rd);
        g_counts.cover_area += sil * (1 + std::min(r1, r2));
        ++g_counts.quads;
      } else g_counts.cover_area += sil;
    }
    const long i0 = long(std::ceil(x0 - 0.5)), i1 = long(std::floor(x1 - 0.5));
    const long j0 = long(std::ceil(y0 - 0.5)), j1 = long(std::floor(y1 - 0.5));
    if (i1 < i0 || j1 < j0) { ++g_counts.bbox_empty; continue; }
    std::uint64_t inside = 0;
    if ((i1 - i0 + 1) * (j1 - j0 + 1) > 400) { g_counts.centres += (i1 - i0 + 1) * (j1 - j0 + 1) / 2; continue; }
    for (long i = i0; i <= i1; ++i)
      for (long j = j0; j <= j1; ++j) {
        glm::dvec2 q(i + 0.5, j + 0.5);
        bool in = false;
        for (int f = 0; f < 4 && !in; ++f) {
          glm::dvec2 a = s[tet[(f + 1) & 3]], b = s[tet[(f + 2) & 3]], c = s[tet[(f + 3) & 3]];
          double o = orient(a, b, c);
          if (o == 0) continue;
          double u = orient(a, b, q) / o, v = orient(b, c, q) / o, w = orient(c, a, q) / o;
          in = u >= 0 && v >= 0 && w >= 0;
        }
        inside += in;
      }
    if (!inside) ++g_counts.sil_empty;
    g_counts.centres += inside;
  }
}

void run(benchmark::State& state, const TimeSeries& series, double alpha, double beta, int size) {
  // TVIV_TABLE_CACHE: a 4-cube table cache file, loaded if present and saved after the run (a
  // seeded cache leaves out the table generation of the cases first met; cold, the first two
  // Marschner-Lobb pairs spend about 27 s generating 11,320 entries).
  const char* cache_env = std::getenv("TVIV_TABLE_CACHE");
  TableOptions table_options;
  if (cache_env) table_options.cache_file = cache_env;
  const GridTables tables = make_grid_tables(series.grid(), table_options);
  auto* lazy = dynamic_cast<LazyIntervalTable*>(tables.interval.get());
  const std::uint64_t seeded_entries = lazy ? lazy->stats().entries : 0;
  std::vector<double> times;
  for (std::size_t k = 0; k < series.step_count(); ++k) times.push_back(series.time(k));
  const auto box = grid_bounds(series.grid());
  const Camera camera = fit_camera(box[0], box[1], {0.35, -0.55, -1.0}, Projection::orthographic,
                                   size, size);
  GlRenderer& gl = renderer(size);
  const bool overlap = state.range(0) != 0;
  // TVIV_LONG_RUN_CLASSIFICATION=cpu_covering draws with the CPU's covering triangles (else the
  // default classification, DrawList{}).
  PtClassification classification = DrawList{}.classification;
  if (const char* c = std::getenv("TVIV_LONG_RUN_CLASSIFICATION")) {
    const std::string name = c;
    if (name == "cpu_covering") classification = PtClassification::cpu_covering;
    else if (name == "geometry_shader") classification = PtClassification::geometry_shader;
    else throw std::invalid_argument("TVIV_LONG_RUN_CLASSIFICATION: geometry_shader or cpu_covering");
  }
  for (auto _ : state) {
    double sink_s = 0, render_s = 0, project_s = 0, render_wait_s = 0;
    std::uint64_t tets = 0, simplices = 0;
    DepthAccumulator sum(size, size);  // pairs summed in pair order, as scenes do
    ImageF pair_image;
    ExtractStats es;
    const bool trace = std::getenv("TVIV_LONG_RUN_RSS_TRACE") != nullptr;
    const bool tet_counts = std::getenv("TVIV_LONG_RUN_TET_STATS") != nullptr;
    auto draw = [&](const ThickTetMesh& mesh, std::size_t pair_simplices, std::size_t pair_index) {
      if (trace) std::fprintf(stderr, "pair %zu: before draw %.0f MB (peak %.0f)", pair_index, current_rss_mb(), peak_rss_mb());
      const auto t_render = Clock::now();
      DrawList list;
      list.variant = PtVariant::ray;
      list.classification = classification;
      list.volumes.push_back({&mesh, 1.0, ColorMap::paper(times)});
      gl.render(list, camera, pair_image);
      sum.add(pair_image);
      render_s += seconds_since(t_render);
      if (trace)
        std::fprintf(stderr, ", after %.0f MB (peak %.0f); %zu tets, %zu points, %zu simplices\n",
                     current_rss_mb(), peak_rss_mb(), mesh.tets.size(), mesh.points.size(), pair_simplices);
      if (tet_counts) tet_stats(mesh, camera);
      tets += mesh.tets.size();
      simplices += pair_simplices;
    };
    const auto t0 = Clock::now();
    // As tviv render's scene runner: no provenance (tet_class, tet_source) for the renderer.
    ProjectOptions po = projection_options(series.grid());
    po.tet_provenance = false;
    if (!overlap) {
      stream_projection(
          series, tables, interval_options(alpha, beta), po, ProjectionKernel::filtered,
          [&](ProjectedPair& p) {
            const auto t_sink = Clock::now();
            project_s += p.stats.classify_seconds + p.stats.emit_seconds;
            draw(p.tets, p.volume->mesh.simplices.size(), p.volume->pair_index);
            sink_s += seconds_since(t_sink);
          },
          &es);
    } else {
      // Producer / consumer of depth 1: a thread extracts and projects pair k + 1 while this one
      // (the GL context's) draws pair k; the producer waits while the slot is full, so at most
      // two pairs' tetrahedra are held (the one drawn, the one handed on).
      struct Handed {
        ThickTetMesh tets;
        std::size_t simplices = 0, index = 0;
      };
      std::mutex m;
      std::condition_variable cv;
      std::optional<Handed> slot;
      bool produced = false, stop = false;
      std::exception_ptr error;
      std::thread producer([&] {
        try {
          stream_projection(
              series, tables, interval_options(alpha, beta), po, ProjectionKernel::filtered,
              [&](ProjectedPair& p) {
                const auto t_sink = Clock::now();
                project_s += p.stats.classify_seconds + p.stats.emit_seconds;
                Handed h{std::move(p.tets), p.volume->mesh.simplices.size(), p.volume->pair_index};
                std::unique_lock lock(m);
                cv.wait(lock, [&] { return !slot || stop; });
                if (stop) throw std::runtime_error("consumer stopped");
                slot = std::move(h);
                cv.notify_all();
                sink_s += seconds_since(t_sink);
              },
              &es);
        } catch (...) {
          error = std::current_exception();
        }
        std::lock_guard lock(m);
        produced = true;
        cv.notify_all();
      });
      try {
        for (;;) {
          const auto t_wait = Clock::now();
          std::unique_lock lock(m);
          cv.wait(lock, [&] { return slot || produced; });
          render_wait_s += seconds_since(t_wait);
          if (!slot) break;
          Handed h = std::move(*slot);
          slot.reset();
          cv.notify_all();
          lock.unlock();
          draw(h.tets, h.simplices, h.index);
        }
      } catch (...) {
        {
          std::lock_guard lock(m);
          stop = true;
          cv.notify_all();
        }
        producer.join();
        throw;
      }
      producer.join();
      if (error) std::rethrow_exception(error);
    }
    const double total_s = seconds_since(t0);
    const double pairs = double(es.step_pairs ? es.step_pairs : 1);
    state.counters["total_s"] = total_s;
    // Extraction: the stream's wall time less projection and the time in the sink (the draw, or
    // with overlap the wait for the slot).
    state.counters["extract_s"] = es.total_seconds - project_s - sink_s;
    if (overlap) state.counters["draw_wait_s"] = render_wait_s;
    state.counters["project_s"] = project_s;
    state.counters["render_s"] = render_s;
    state.counters["s_per_pair"] = total_s / pairs;
    state.counters["M_simplices"] = double(simplices) / 1e6;
    state.counters["M_tets"] = double(tets) / 1e6;
    state.counters["render_Mtets/s"] = render_s > 0 ? double(tets) / 1e6 / render_s : 0;
    state.counters["peak_rss_MB"] = peak_rss_mb();
    if (g_counts.n) {
      state.counters["f_zero_dt"] = double(g_counts.zero_dt) / g_counts.n;
      state.counters["f_bbox_empty"] = double(g_counts.bbox_empty) / g_counts.n;
      state.counters["f_sil_empty"] = double(g_counts.sil_empty) / g_counts.n;
      state.counters["cover_over_sil"] = g_counts.cover_area / g_counts.sil_area;
      state.counters["f_quads"] = double(g_counts.quads) / g_counts.n;
      state.counters["sil_px"] = g_counts.sil_area / g_counts.n;
      state.counters["centres_per_tet"] = double(g_counts.centres) / g_counts.n;
    }
    state.counters["seeded_entries"] = double(seeded_entries);
    state.counters["table_misses"] = double(es.misses);
    state.counters["miss_s"] = es.miss_seconds;
    benchmark::DoNotOptimize(sum.pieces());
  }
  if (cache_env && lazy) lazy->save(cache_env);
}

// The CPU side before the renderer alone: the stream of step pairs extracted (project:0) or
// extracted and projected (project:1), each pair dropped by a sink that reads only its sizes.
// CPU seconds (user + sys of the process, all threads) are what the stages cost on a shared
// machine; the project:1 / project:0 ratio of one run's two cases is the projection's share.
void run_stream(benchmark::State& state, const TimeSeries& series, double alpha, double beta) {
  const char* cache_env = std::getenv("TVIV_TABLE_CACHE");
  TableOptions table_options;
  if (cache_env) table_options.cache_file = cache_env;
  const GridTables tables = make_grid_tables(series.grid(), table_options);
  auto* lazy = dynamic_cast<LazyIntervalTable*>(tables.interval.get());
  const bool project = state.range(0) != 0;
  for (auto _ : state) {
    ExtractStats es;
    ProjectStats ps;
    std::uint64_t simplices = 0, tets = 0;
    const auto cpu0 = cpu_seconds();
    const auto t0 = Clock::now();
    if (project)
      stream_projection(
          series, tables, interval_options(alpha, beta), projection_options(series.grid()),
          ProjectionKernel::filtered,
          [&](ProjectedPair& p) {
            simplices += p.volume->mesh.simplices.size();
            tets += p.tets.tets.size();
          },
          &es, &ps);
    else
      stream_pair_volumes(series, tables, interval_options(alpha, beta),
                          [&](const PairVolume& p) { simplices += p.mesh.simplices.size(); }, &es);
    const double total_s = seconds_since(t0);
    const auto cpu1 = cpu_seconds();
    const double pairs = double(es.step_pairs ? es.step_pairs : 1);
    const double project_s = ps.classify_seconds + ps.emit_seconds;
    state.counters["total_s"] = total_s;
    state.counters["extract_s"] = es.total_seconds - project_s;
    state.counters["project_s"] = project_s;
    state.counters["user_s"] = cpu1[0] - cpu0[0];
    state.counters["sys_s"] = cpu1[1] - cpu0[1];
    state.counters["cpu_s_per_pair"] = (cpu1[0] + cpu1[1] - cpu0[0] - cpu0[1]) / pairs;
    state.counters["M_simplices"] = double(simplices) / 1e6;
    state.counters["M_tets"] = double(tets) / 1e6;
    state.counters["project_Msimplices/s"] = project_s > 0 ? double(simplices) / 1e6 / project_s : 0;
    state.counters["peak_rss_MB"] = peak_rss_mb();
    state.counters["table_misses"] = double(es.misses);
    // The extraction's phases (thread-seconds; merge and load are serial, wall).
    state.counters["x_load_s"] = es.load_seconds;
    state.counters["x_scan_s"] = es.scan_seconds;
    state.counters["x_lookup_s"] = es.lookup_seconds;
    state.counters["x_emit_s"] = es.emit_seconds;
    state.counters["x_merge_s"] = es.merge_seconds;
  }
  if (cache_env && lazy) lazy->save(cache_env);
}

// The projection alone, on the first `pairs` step pairs of the 64^3 series (extracted once, held):
// each iteration projects every pair, either into fresh arrays (project_simplices returning a
// new ThickTetMesh, as every pair did before session 8) or into one reused ThickTetMesh and
// ProjectionScratch (what stream_projection does), with or without the tetrahedra's provenance
// (tet_class, tet_source; the renderer reads neither). Counters: simplices per second of wall
// time and process CPU nanoseconds (user + sys, all threads) per simplex; compare the cases of
// one run (same-run ratios).
void run_project(benchmark::State& state, const TimeSeries& series, double alpha, double beta,
                 int pairs) {
  const char* cache_env = std::getenv("TVIV_TABLE_CACHE");
  TableOptions table_options;
  if (cache_env) table_options.cache_file = cache_env;
  const GridTables tables = make_grid_tables(series.grid(), table_options);
  std::vector<SimplexMesh4> meshes;
  stream_pair_volumes(series, tables, interval_options(alpha, beta, 0, std::size_t(pairs)),
                      [&](const PairVolume& p) { meshes.push_back(p.mesh); });
  const bool reused = state.range(0) != 0, provenance = state.range(1) != 0;
  ProjectOptions po = projection_options(series.grid());
  po.tet_provenance = provenance;
  ThickTetMesh out;
  ProjectionScratch scratch;
  std::uint64_t simplices = 0, tets = 0;
  double cpu = 0, classify_s = 0, emit_s = 0;
  for (auto _ : state) {
    const auto c0 = cpu_seconds();
    for (const SimplexMesh4& m : meshes) {
      ProjectStats ps;
      if (reused) {
        project_simplices(m, po, ProjectionKernel::filtered, out, scratch, &ps);
        tets += out.tets.size();
      } else {
        const ThickTetMesh fresh = project_simplices(m, po, ProjectionKernel::filtered, &ps);
        tets += fresh.tets.size();
      }
      simplices += m.simplices.size();
      classify_s += ps.classify_seconds;
      emit_s += ps.emit_seconds;
    }
    const auto c1 = cpu_seconds();
    cpu += c1[0] + c1[1] - c0[0] - c0[1];
  }
  state.counters["Msimplices/s"] =
      benchmark::Counter(double(simplices) / 1e6, benchmark::Counter::kIsRate);
  state.counters["cpu_ns/simplex"] = simplices ? cpu * 1e9 / double(simplices) : 0;
  state.counters["tets/simplex"] = simplices ? double(tets) / double(simplices) : 0;
  // Wall time of the classification and of the emission (the decomposition), per iteration.
  state.counters["classify_s"] = classify_s / double(state.iterations());
  state.counters["emit_s"] = emit_s / double(state.iterations());
  if (cache_env) {
    if (auto* lazy = dynamic_cast<LazyIntervalTable*>(tables.interval.get())) lazy->save(cache_env);
  }
}

void register_all() {
  const char* field_env = std::getenv("TVIV_LONG_RUN_FIELD");
  const std::string field = field_env ? field_env : "marschner-lobb";
  std::array<double, 2> interval{0, 0};
  for (const SyntheticInfo& s : synthetic_fields())
    if (s.name == field) interval = {s.suggested_interval[0], s.suggested_interval[1]};
  if (field == "marschner-lobb") interval = {0.45, 0.55};
  // TVIV_LONG_RUN_INTERVAL="alpha beta" overrides the interval.
  if (const char* iv = std::getenv("TVIV_LONG_RUN_INTERVAL"))
    std::sscanf(iv, "%lf %lf", &interval[0], &interval[1]);
  for (int steps : {3, 10, 30, 99}) {
    benchmark::RegisterBenchmark(
        ("LongRun/" + field + "/steps:" + std::to_string(steps)).c_str(),
        [field, steps, interval](benchmark::State& state) {
          SyntheticOptions o;
          o.dims = {64, 64, 64};
          o.steps = steps;
          run(state, make_synthetic_series(field, o), interval[0], interval[1], 1024);
        })
        ->ArgName("overlap")
        ->Arg(0)
        ->Arg(1)
        ->Iterations(1)
        ->Unit(benchmark::kSecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(
        ("LongRunStream/" + field + "/steps:" + std::to_string(steps)).c_str(),
        [field, steps, interval](benchmark::State& state) {
          SyntheticOptions o;
          o.dims = {64, 64, 64};
          o.steps = steps;
          run_stream(state, make_synthetic_series(field, o), interval[0], interval[1]);
        })
        ->ArgName("project")
        ->Arg(0)
        ->Arg(1)
        ->Iterations(1)
        ->Unit(benchmark::kSecond)
        ->UseRealTime();
  }
  benchmark::RegisterBenchmark(
      ("LongRunProject/" + field + "/pairs:3").c_str(),
      [field, interval](benchmark::State& state) {
        SyntheticOptions o;
        o.dims = {64, 64, 64};
        o.steps = 4;
        run_project(state, make_synthetic_series(field, o), interval[0], interval[1], 3);
      })
      ->ArgNames({"reused", "provenance"})
      ->Args({0, 1})
      ->Args({1, 1})
      ->Args({1, 0})
      ->Iterations(4)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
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
      ->ArgName("overlap")
      ->Arg(0)
      ->Arg(1)
      ->Iterations(1)
      ->Unit(benchmark::kSecond)
      ->UseRealTime();
}

}  // namespace

int main(int argc, char** argv) {
#ifdef __GLIBC__
  // As `tviv render` (keep_large_blocks_out_of_the_heap, apps/tviv/cmd_extract.cpp): blocks of
  // 128 kB and more are mapped, so each pair's freed buffers go back to the system instead of
  // fragmenting the heap (without it the peak grew pair after pair: 629 MB after pair 1, 935 MB
  // after pair 9 of 64^3 Marschner-Lobb).
  // TVIV_LONG_RUN_MMAP_THRESHOLD=BYTES sets another threshold (0: glibc's dynamic default).
  const char* threshold = std::getenv("TVIV_LONG_RUN_MMAP_THRESHOLD");
  const long bytes = threshold ? std::atol(threshold) : 128 * 1024;
  if (bytes > 0) ::mallopt(M_MMAP_THRESHOLD, int(bytes));
#endif
  benchmark::Initialize(&argc, argv);
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
