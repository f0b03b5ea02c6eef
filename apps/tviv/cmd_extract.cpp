// tviv extract: the 4D interval volume alpha <= f <= beta of a time series as 4-simplices (.tv4),
// with its boundary pieces and time slices (.vtu), a stats/JSON report and the consistency
// verdicts. The extraction pieces shared with `tviv validate` are defined here too.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#ifdef __GLIBC__  // set by the standard headers above
#include <malloc.h>
#endif

#include "cli.hpp"
#include "extraction.hpp"
#include "series_arg.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/progress.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/extract_io.hpp"
#include "tviv/geometry/slice.hpp"
#include "tviv/geometry/table_cache.hpp"
#include "tviv/validate/consistency.hpp"
#include "tviv/validate/consistency_stream.hpp"

namespace tviv::cli {

const TimeSeries& extraction_series(const Extraction& x) { return x.series; }
const SimplexMesh4& extraction_mesh(const Extraction& x) { return x.mesh; }
const VolumeContext& extraction_context(const Extraction& x) { return x.context; }
double extraction_alpha(const ExtractArgs& a) { return a.alpha; }
const SeriesArgs& extraction_series_args(const ExtractArgs& a) { return a.series; }
double extraction_beta(const ExtractArgs& a) { return a.beta; }

void add_extract_options(CLI::App* sub, ExtractArgs& a) {
  add_series_options(sub, a.series);
  sub->add_option("--alpha", a.alpha, "lower isovalue")->required();
  sub->add_option("--beta", a.beta, "upper isovalue (alpha <= beta)")->required();
  sub->add_option("--table-cache", a.table_cache,
                  "4-cube table cache file: loaded if it exists, saved after extraction");
  sub->add_option("--table-capacity", a.table_capacity,
                  "4-cube table cache: most entries held at once (0 = unbounded; output ignores it)");
  sub->add_option("--table-policy", a.table_policy, "4-cube table cache eviction policy")
      ->check(CLI::IsMember({"clock", "lru", "fifo", "random"}));
  sub->add_option("--chunk-cells", a.chunk_cells, "cells per parallel task (output ignores it)")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--exhaustive-checks", a.exhaustive_checks,
                "check every facet one by one (sorted) instead of the facet certificate "
                "(cells against their table entries; same verdict, slower)");
}

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string synthetic_name(const ExtractArgs& a) {
  if (a.series.data.size() != 1 || !a.series.variables_as_steps.empty()) return "";
  std::string name = a.series.data.front();
  if (name.rfind("synthetic:", 0) == 0) name = name.substr(10);
  return is_synthetic_name(name) ? name : "";
}
}  // namespace

TimeSeries open_extract_series(const ExtractArgs& a) {
  check_interval(a.alpha, a.beta);
  TimeSeries series = open_series_arg(a.series);
  if (series.step_count() < 2)
    throw InputError(series.step_count() ? series.step(0).source : "", "--steps",
                     "extraction needs at least two time steps, the series has " +
                         std::to_string(series.step_count()));
  return series;
}

// The series and the table, ready to extract (nothing extracted yet).
Extraction prepare_extraction(const ExtractArgs& a) {
  Extraction x;
  x.series = open_extract_series(a);
  const auto t_table = Clock::now();
  TableOptions topt;
  topt.cache_file = a.table_cache;  // used for the lazily cached 4-cube table only
  topt.capacity = a.table_capacity;
  topt.policy = parse_cache_policy(a.table_policy);
  x.tables = make_grid_tables(x.series.grid(), topt);
  if (!a.table_cache.empty())
    if (auto* lazy = dynamic_cast<LazyIntervalTable*>(x.tables.interval.get()))
      x.cache_loaded = lazy->stats().entries;
  x.table_seconds = since(t_table);
  x.context = volume_context(x.series, 0, x.series.step_count() - 1, a.alpha, a.beta);
  return x;
}

ExtractOptions extract_options(const ExtractArgs& a) {
  ExtractOptions o = interval_options(a.alpha, a.beta);
  o.chunk_cells = a.chunk_cells;
  o.count_distinct_cases = true;
  return o;
}

ExtractTables extract_tables(const Extraction& x) { return x.tables.view(); }

void save_table_cache(const ExtractArgs& a, Extraction& x) {
  if (!a.table_cache.empty())
    if (auto* lazy = dynamic_cast<LazyIntervalTable*>(x.tables.interval.get()))
      x.cache_saved = lazy->save(a.table_cache);
}

Extraction run_extraction(const ExtractArgs& a) {
  Extraction x = prepare_extraction(a);
  x.mesh = extract_interval_volume(x.series, extract_tables(x), extract_options(a), &x.stats);
  save_table_cache(a, x);
  return x;
}

// Keeps large blocks out of the main heap. glibc raises its mmap threshold (up to 32 MiB) each
// time a large mmapped block is freed, so after the first step pair the per-pair buffers that
// are not reused (step values, chunk buffers, hash buckets) come from the heap, between
// long-lived small blocks, and the freed holes stay resident: the peak crept from 84 MB (3
// steps of 48^3 blobs) to 92 MB (99 steps). With the threshold fixed at glibc's default of
// 128 KiB every large block goes back to the system when freed (bench/RESULTS.md "Memory over
// long series"; the time cost measured there is within noise because the big piece buffers are
// reused, not re-mapped, from pair to pair).
void keep_large_blocks_out_of_the_heap() {
#ifdef __GLIBC__
  ::mallopt(M_MMAP_THRESHOLD, 128 * 1024);
#endif
}

std::optional<std::pair<double, std::string>> expected_volume(const ExtractArgs& a,
                                                              const TimeSeries& series);

// The checks `tviv extract` runs (facets, orientations, the closed-form volume where the field
// has one; `tviv validate` adds the slices and TetGen).
ValidateOptions extract_validate_options(const ExtractArgs& a, const TimeSeries& series) {
  ValidateOptions vo;
  vo.tetgen = false;
  if (const auto e = expected_volume(a, series)) {
    vo.expected_volume = e->first;
    vo.expected_volume_what = e->second;
  }
  return vo;
}

// The facet certificate against the extraction's own table, or the per-facet form.
FacetCheckForm facet_check_form(const ExtractArgs& a, const Extraction& x) {
  return FacetCheckForm{x.tables.interval.get(), a.exhaustive_checks, &x.series};
}

// The extraction written to `out` pair by pair, and validated pair by pair when `validate`
// (StreamingConsistency: the same report as on the whole volume): memory does not grow with the
// number of steps (x.mesh stays empty).
Extraction run_extraction_streaming(const ExtractArgs& a, const std::filesystem::path& out,
                                    bool validate) {
  keep_large_blocks_out_of_the_heap();
  Extraction x = prepare_extraction(a);
  SimplexMeshStreamWriter writer(out);  // checks the output folder before any work
  Progress progress("extract", x.series.step_count() - 1, a.progress);
  std::unique_ptr<StreamingConsistency> checks;
  if (validate)
    checks = std::make_unique<StreamingConsistency>(x.context, extract_validate_options(a, x.series),
                                                    facet_check_form(a, x));
  extract_interval_volume_streaming(
      x.series, extract_tables(x), extract_options(a),
      [&](const ExtractedPiece& piece) {
        progress.advance();
        writer.append(piece.mesh);
        if (checks) {
          const auto t = Clock::now();
          checks->add(piece);
          x.streamed_validate_seconds += since(t);
        }
      },
      &x.stats);
  if (checks) {
    const auto t = Clock::now();
    x.streamed_report = checks->finish();
    x.streamed_validate_seconds += since(t);
  }
  writer.finish();
  save_table_cache(a, x);
  return x;
}

// `tviv validate`: the extraction streamed through every check (extract's, plus the slices at
// the first and last step against the 3D interval table and TetGen on the surface boundaries
// there), without keeping the volume.
std::shared_ptr<Extraction> run_validation_streaming(const ExtractArgs& a, ConsistencyReport& report) {
  keep_large_blocks_out_of_the_heap();
  Extraction x = prepare_extraction(a);
  const auto table3 = make_slice_table(x.series.grid());
  ValidateOptions vo = extract_validate_options(a, x.series);
  vo.tetgen = true;
  vo.table3 = table3.get();
  vo.series = &x.series;
  {
    StreamingConsistency checks(x.context, vo, facet_check_form(a, x));
    Progress progress("validate", x.series.step_count() - 1, a.progress);
    extract_interval_volume_streaming(
        x.series, extract_tables(x), extract_options(a),
        [&](const ExtractedPiece& piece) {
          checks.add(piece);
          progress.advance();
        },
        &x.stats);
    report = checks.finish();
  }
  save_table_cache(a, x);
  return std::make_shared<Extraction>(std::move(x));
}

// The closed-form total 4-volume where the field has one (synthetic linear fields and the
// constant plate on box domains), with what it is.
std::optional<std::pair<double, std::string>> expected_volume(const ExtractArgs& a,
                                                              const TimeSeries& series) {
  const std::string name = synthetic_name(a);
  if (name.empty() || a.series.scale_steps > 0 || a.series.resample_tetgen == "sphere") return std::nullopt;
  const auto box = grid_bounds(series.grid());
  const std::array<double, 4> lo{box[0][0], box[0][1], box[0][2], series.time(0)};
  const std::array<double, 4> hi{box[1][0], box[1][1], box[1][2],
                                 series.time(series.step_count() - 1)};
  if (name == "linear")
    return std::pair{linear_slab_volume(lo, hi, a.series.synthetic.linear, 0.0, a.alpha, a.beta),
                     std::string("closed-form slab volume")};
  if (name == "ramp")
    return std::pair{linear_slab_volume(lo, hi, {1, 0, 0, 4}, 0.0, a.alpha, a.beta),
                     std::string("closed-form slab volume")};
  if (name == "constant-plate") {
    const double v = a.series.synthetic.plate_value;
    double domain = 1;
    for (int c = 0; c < 4; ++c) domain *= hi[c] - lo[c];
    const bool inside = interval_digit(v, a.alpha, a.beta) == 1;
    return std::pair{inside ? domain : 0.0,
                     std::string(inside ? "domain volume (field inside everywhere)" : "zero (field outside)")};
  }
  return std::nullopt;
}

std::shared_ptr<Extraction> run_extraction_shared(const ExtractArgs& a) {
  return std::make_shared<Extraction>(run_extraction(a));
}

std::shared_ptr<ExtractArgs> add_extract_options(CLI::App* sub) {
  auto a = std::make_shared<ExtractArgs>();
  add_extract_options(sub, *a);
  return a;
}

std::optional<std::pair<double, std::string>> extraction_expected_volume(const ExtractArgs& a,
                                                                         const Extraction& x) {
  return expected_volume(a, x.series);
}

nlohmann::json stats_json(const Extraction& x) {
  const ExtractStats& s = x.stats;
  const TableStats t = x.tables.interval->stats();
  const auto* lazy = dynamic_cast<const LazyIntervalTable*>(x.tables.interval.get());
  const std::uint64_t cache_capacity = lazy ? lazy->capacity() : 0;
  const std::string cache_policy = lazy ? to_string(lazy->policy()) : "whole table";
  return {{"grid", grid_kind_name(grid_kind(x.series.grid()))},
          {"steps", x.series.step_count()},
          {"cells_visited", s.cells_visited},
          {"cells_trivial", s.cells_trivial},
          {"cells_crossed", s.cells_crossed},
          {"cells_flipped", s.cells_flipped},
          {"cells_folded", s.cells_folded},
          {"cells_degenerate", s.cells_degenerate},
          {"distinct_cases", s.distinct_cases},
          {"simplices", s.simplices},
          {"vertices", s.vertices},
          {"cache",
           {{"lookups", s.lookups},
            {"hits", s.hits},
            {"misses", s.misses},
            {"hit_rate", s.lookups ? double(s.hits) / double(s.lookups) : 0.0},
            {"miss_seconds", s.miss_seconds},
            {"entries", t.entries},
            {"bytes", t.bytes},
            {"evictions", t.evictions},
            {"capacity", cache_capacity},
            {"policy", cache_policy},
            {"loaded_from_file", x.cache_loaded},
            {"saved_to_file", x.cache_saved}}},
          {"seconds",
           {{"table", x.table_seconds},
            {"load", s.load_seconds},
            {"scan", s.scan_seconds},
            {"lookup", s.lookup_seconds},
            {"emit", s.emit_seconds},
            {"merge", s.merge_seconds},
            {"extract_total", s.total_seconds}}}};
}

nlohmann::json report_json(const ConsistencyReport& r) {
  nlohmann::json checks = nlohmann::json::array();
  for (const auto& c : r.checks) checks.push_back(to_json(c));
  return {{"passed", r.passed()},
          {"checks", checks},
          {"facets",
           {{"distinct", r.facets.facets},
            {"interior", r.facets.interior},
            {"alpha", r.facets.on_alpha},
            {"beta", r.facets.on_beta},
            {"grid", r.facets.on_grid},
            {"time_start", r.facets.on_time_start},
            {"time_end", r.facets.on_time_end},
            {"cracks", r.facets.unmatched},
            {"overshared", r.facets.overshared},
            {"same_orientation", r.facets.same_orientation}}},
          {"simplex_volumes",
           {{"positive", r.volumes.positive},
            {"inverted", r.volumes.inverted},
            {"zero", r.volumes.zero},
            {"zero_forced", r.volumes.zero_forced},
            {"total_4_volume", r.volumes.total}}}};
}

void print_stats(std::ostream& os, const Extraction& x) {
  const ExtractStats& s = x.stats;
  os << "cells " << s.cells_visited << " visited, " << s.cells_crossed << " crossed ("
     << s.distinct_cases << " distinct cases); " << s.simplices << " 4-simplices, " << s.vertices
     << " vertices\ncache: " << s.lookups << " lookups, " << s.hits << " hits, " << s.misses
     << " misses (" << s.miss_seconds << " s in misses), " << x.tables.interval->stats().evictions
     << " evictions\ntime: table " << x.table_seconds
     << " s, load " << s.load_seconds << " s, scan " << s.scan_seconds << " s, lookup "
     << s.lookup_seconds << " s, emit " << s.emit_seconds << " s, merge " << s.merge_seconds
     << " s; extraction " << s.total_seconds << " s wall\n";
}

namespace {

std::string slice_label(double c) {
  std::ostringstream os;
  os.precision(10);
  os << c;
  return os.str();
}

int run_extract(const ExtractArgs& a, Context& ctx, const std::string& out,
                bool boundaries, const std::vector<double>& slices, bool stats, bool json,
                bool validate) {
  namespace fs = std::filesystem;
  const fs::path out_path(out);
  if (out_path.extension() != ".tv4")
    throw InputError(out, "-o", "the 4-simplices are written as .tv4 (see extract_io.hpp)");
  // Without pieces or slices (which need the whole volume at once) the volume is streamed to
  // the file, and checked, one step pair at a time: flat memory over long series.
  const bool streaming = !boundaries && slices.empty();
  Extraction x = streaming ? run_extraction_streaming(a, out_path, validate) : run_extraction(a);
  warn_if_empty_volume("extract", x.stats.simplices, a.alpha, a.beta);
  const double t1 = x.series.time(0), t2 = x.series.time(x.series.step_count() - 1);
  for (double c : slices)
    if (!std::isfinite(c) || c < t1 || c > t2)
      throw InputError("", "--slice " + slice_label(c),
                       "outside the volume's time range [" + slice_label(t1) + ", " +
                           slice_label(t2) + "]");
  nlohmann::json files = nlohmann::json::array();
  const auto t_write = Clock::now();
  if (!streaming) write_simplex_mesh(out_path, x.mesh);
  files.push_back(out_path.string());
  const fs::path stem = out_path.parent_path() / out_path.stem();
  auto beside = [&](const std::string& suffix) { return fs::path(stem.string() + suffix); };
  nlohmann::json pieces;
  if (boundaries) {
    const BoundaryClassifier cls(x.context.grid, 0, x.series.step_count() - 1, a.alpha, a.beta);
    const BoundaryPieces b = extract_boundary_pieces(x.mesh, cls);
    const std::pair<const char*, const TetMesh4*> iso[] = {{"_iso_alpha.vtu", &b.iso_alpha},
                                                           {"_iso_beta.vtu", &b.iso_beta}};
    for (const auto& [suffix, m] : iso) {
      write_vtu(beside(suffix), *m);
      files.push_back(beside(suffix).string());
    }
    const std::pair<const char*, const TetMesh3*> vol[] = {{"_volume_t1.vtu", &b.volume_start},
                                                           {"_volume_t2.vtu", &b.volume_end}};
    for (const auto& [suffix, m] : vol) {
      write_vtu(beside(suffix), *m);
      files.push_back(beside(suffix).string());
    }
    const std::pair<const char*, const TriMesh3*> surf[] = {
        {"_surface_alpha_t1.vtu", &b.surface_alpha_start},
        {"_surface_beta_t1.vtu", &b.surface_beta_start},
        {"_surface_alpha_t2.vtu", &b.surface_alpha_end},
        {"_surface_beta_t2.vtu", &b.surface_beta_end}};
    for (const auto& [suffix, m] : surf) {
      write_vtu(beside(suffix), *m);
      files.push_back(beside(suffix).string());
    }
    pieces = {{"iso_alpha_tets", b.iso_alpha.tets.size()},
              {"iso_beta_tets", b.iso_beta.tets.size()},
              {"volume_t1_tets", b.volume_start.tets.size()},
              {"volume_t2_tets", b.volume_end.tets.size()},
              {"surface_alpha_t1_triangles", b.surface_alpha_start.triangles.size()},
              {"surface_beta_t1_triangles", b.surface_beta_start.triangles.size()},
              {"surface_alpha_t2_triangles", b.surface_alpha_end.triangles.size()},
              {"surface_beta_t2_triangles", b.surface_beta_end.triangles.size()},
              {"boundary_facets", b.boundary_facets},
              {"grid_facets", b.grid_facets},
              {"unclassified_facets", b.unclassified_facets}};
  }
  nlohmann::json slice_info = nlohmann::json::array();
  for (double c : slices) {
    SliceStats st;
    const TetMesh3 s = slice_at_time(x.mesh, c, t1, t2, &st);
    const fs::path file = beside("_slice_" + slice_label(c) + ".vtu");
    write_vtu(file, s);
    files.push_back(file.string());
    slice_info.push_back({{"time", c},
                          {"file", file.string()},
                          {"tets", s.tets.size()},
                          {"volume", total_volume3(s)},
                          {"degenerate_dropped", st.degenerate_dropped}});
  }
  // Streaming writes while extracting: its write time is inside the extraction's wall time.
  const double write_seconds = streaming ? 0.0 : since(t_write);
  nlohmann::json report = {{"command", "extract"},
                           {"alpha", a.alpha},
                           {"beta", a.beta},
                           {"times", {t1, t2}},
                           {"stats", stats_json(x)},
                           {"files", files},
                           {"write_seconds", write_seconds},
                           {"streamed", streaming}};
  if (boundaries) report["boundaries"] = pieces;
  if (!slices.empty()) report["slices"] = slice_info;
  bool passed = true;
  if (validate) {
    const auto t_val = Clock::now();
    const ConsistencyReport r =
        x.streamed_report ? *x.streamed_report
                          : validate_interval_volume(x.mesh, x.context,
                                                     extract_validate_options(a, x.series),
                                                     facet_check_form(a, x));
    report["validation"] = report_json(r);
    report["stats"]["seconds"]["validate"] =
        x.streamed_report ? x.streamed_validate_seconds : since(t_val);
    passed = r.passed();
    if (!ctx.common.quiet && !json) std::cerr << r.summary();
  }
  if (json) std::cout << report.dump(2) << "\n";
  if (stats && !json) print_stats(std::cout, x);
  if (!ctx.common.quiet)
    std::cerr << "tviv extract: " << x.stats.simplices << " 4-simplices over "
              << x.series.step_count() << " steps -> " << out_path.string() << "\n";
  return passed ? kExitOk : kExitCheckFailed;
}

}  // namespace

void register_extract(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("extract", "compute the 4D interval volume alpha <= f <= beta");
  auto a = std::make_shared<ExtractArgs>();
  auto out = std::make_shared<std::string>();
  auto boundaries = std::make_shared<bool>(false);
  auto slices = std::make_shared<std::vector<double>>();
  auto stats = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  auto no_validate = std::make_shared<bool>(false);
  add_extract_options(sub, *a);
  sub->add_option("-o,--output", *out, "output .tv4 file (pieces and slices are written beside it)")
      ->required();
  sub->add_flag("--boundaries", *boundaries,
                "also write the isosurfaces in time, the volumes at t1/t2 and the surface boundaries");
  sub->add_option("--slice", *slices, "also write the slice at time c (any c in [t1, t2]; repeatable)");
  sub->add_flag("--stats", *stats, "print counts, cache figures and time per phase");
  sub->add_flag("--json", *json, "print the report as JSON on standard output");
  sub->add_flag("--no-validate", *no_validate, "skip the facet and orientation checks");
  ctx.add(sub, [=, &ctx] {
    a->progress = !ctx.common.quiet;
    return run_extract(*a, ctx, *out, *boundaries, *slices, *stats, *json, !*no_validate);
  });
}

}  // namespace tviv::cli
