// tviv extract: the 4D interval volume alpha <= f <= beta of a time series as 4-simplices (.tv4),
// with its boundary pieces (.pvd of one .vtu per step pair for the isosurfaces in time, .vtu at
// t1 and t2) and time slices (.vtu), a stats/JSON report and the consistency verdicts, all
// streamed one step pair at a time. The extraction pieces shared with `tviv validate` are defined here too.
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
#include "distributed.hpp"
#include "extraction.hpp"
#include "series_arg.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io_vtk.hpp"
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
  add_interval_options(sub, a.alpha, a.beta, a.interval);
  sub->add_option("--table-cache", a.table_cache,
                  "4-cube table cache file: loaded if it exists, saved after extraction (the "
                  "name `tviv table sample` takes too)");
  sub->add_option("--table-capacity", a.table_capacity,
                  "4-cube table cache: most entries held at once (0 = unbounded; output ignores it)");
  sub->add_option("--table-policy", a.table_policy, "4-cube table cache eviction policy")
      ->check(CLI::IsMember({"clock", "lru", "fifo", "random"}));
  sub->add_option("--chunk-cells", a.chunk_cells, "cells per parallel task (output ignores it)")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--exhaustive-checks", a.exhaustive_checks,
                "check every facet one by one (sorted) instead of the facet certificate "
                "(cells against their table entries; same verdict, slower)");
  sub->add_option("--blocks", a.blocks,
                  "extract each step pair in B spatial blocks sharing one layer of nodes (or k,l,m "
                  "blocks per axis) and join them; the facet check pairs faces across the block "
                  "seams (output ignores it; under mpirun the ranks share the blocks)");
  // Hidden test hook: a crack at a block seam (BlockFault, distributed.hpp).
  sub->add_flag("--test-seam-crack", a.test_seam_crack,
                "with --blocks: rename one seam crossing of the last block in the first pair")
      ->group("");
}

void set_up_runs(ExtractArgs& a, const Context& ctx) {
  if (a.test_seam_crack && a.blocks.empty())
    throw InputError("", "--test-seam-crack", "needs --blocks");
  a.block_run = block_run(ctx, a.blocks, BlockFault{a.test_seam_crack});
  a.distributed = a.block_run ? nullptr : distributed_run(ctx);
}

void add_run_json(nlohmann::json& report, const ExtractArgs& a) {
  if (a.distributed) report["distributed"] = a.distributed->ranks_json();
  if (a.block_run) {
    report["blocks"] = a.block_run->blocks_json();
    if (a.block_run->distributed()) report["distributed"] = a.block_run->ranks_json();
  }
}

// Where the pieces come from: the ranks' (DistributedRun), the blocks' joined (BlockRun), or
// the one-process extraction (empty).
PieceSource extraction_source(const ExtractArgs& a) {
  return a.block_run ? a.block_run->source() : piece_source(a.distributed);
}

// The checks' options with the facet check left to the blocks when there are blocks.
void leave_facets_to_blocks(const ExtractArgs& a, const Extraction& x, ValidateOptions& vo) {
  if (!a.block_run) return;
  vo.facets = false;
  a.block_run->check_facets(x.context);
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

// The extraction written to `writer` pair by pair, and validated pair by pair when `validate`
// (StreamingConsistency: the same report as on the whole volume): memory does not grow with the
// number of steps (x.mesh stays empty). `per_pair`, when given, gets every step pair as a
// self-contained mesh (boundary pieces, slices) after it is written and checked.
void stream_extraction(const ExtractArgs& a, Extraction& x, SimplexMeshStreamWriter& writer,
                       bool validate, const PairVolumeSink& per_pair = {}) {
  Progress progress("extract", x.series.step_count() - 1, a.progress);
  std::unique_ptr<StreamingConsistency> checks;
  if (validate) {
    ValidateOptions vo = extract_validate_options(a, x.series);
    leave_facets_to_blocks(a, x, vo);
    checks = std::make_unique<StreamingConsistency>(x.context, vo, facet_check_form(a, x));
  }
  auto on_piece = [&](const ExtractedPiece& piece) {
    progress.advance();
    writer.append(piece.mesh);
    if (checks) {
      const auto t = Clock::now();
      checks->add(piece);
      x.streamed_validate_seconds += since(t);
    }
  };
  if (per_pair)
    stream_pair_volumes(
        x.series, x.tables, extract_options(a),
        [&](const PairVolume& pair) {
          on_piece(*pair.piece);
          per_pair(pair);
        },
        &x.stats, extraction_source(a));
  else
    extract_pieces(extraction_source(a), x.series, extract_tables(x), extract_options(a),
                   on_piece, &x.stats);
  if (checks) {
    const auto t = Clock::now();
    x.streamed_report = checks->finish();
    if (a.block_run) a.block_run->put_facet_check(*x.streamed_report);
    x.streamed_validate_seconds += since(t);
  }
}

Extraction run_extraction_streaming(const ExtractArgs& a, const std::filesystem::path& out,
                                    bool validate) {
  keep_large_blocks_out_of_the_heap();
  Extraction x = prepare_extraction(a);
  SimplexMeshStreamWriter writer(out);  // checks the output folder before any work
  stream_extraction(a, x, writer, validate);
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
  leave_facets_to_blocks(a, x, vo);
  {
    StreamingConsistency checks(x.context, vo, facet_check_form(a, x));
    Progress progress("validate", x.series.step_count() - 1, a.progress);
    extract_pieces(
        extraction_source(a), x.series, extract_tables(x), extract_options(a),
        [&](const ExtractedPiece& piece) {
          checks.add(piece);
          progress.advance();
        },
        &x.stats);
    report = checks.finish();
    if (a.block_run) a.block_run->put_facet_check(report);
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

// What run_extract writes besides the .tv4, for the report.
struct ExtractOutputs {
  nlohmann::json files = nlohmann::json::array();
  nlohmann::json pieces;                             // the boundary pieces' counts
  nlohmann::json slices = nlohmann::json::array();   // one entry per --slice
  double write_seconds = 0;
};

void check_slice_times(const TimeSeries& series, const std::vector<double>& slices) {
  const double t1 = series.time(0), t2 = series.time(series.step_count() - 1);
  for (double c : slices)
    if (!std::isfinite(c) || c < t1 || c > t2)
      throw InputError("", "--slice " + slice_label(c),
                       "outside the volume's time range [" + slice_label(t1) + ", " +
                           slice_label(t2) + "]");
}

// The file names beside the .tv4 (X.tv4 -> X_iso_alpha.pvd, X_volume_t1.vtu, ...).
struct OutputNames {
  std::filesystem::path stem;
  std::filesystem::path operator()(const std::string& suffix) const {
    return std::filesystem::path(stem.string() + suffix);
  }
};

// The pieces at t1 and t2 and the slices: one step's worth each, written at the end.
void write_step_outputs(const OutputNames& beside, const BoundaryPieces* start,
                        const BoundaryPieces* end, const std::vector<double>& slices,
                        const std::vector<TetMesh3>& slice_meshes, ExtractOutputs& o,
                        std::vector<std::filesystem::path>& written) {
  auto put = [&](const std::filesystem::path& file, const auto& mesh) {
    write_vtu(file, mesh);
    written.push_back(file);
    o.files.push_back(file.string());
  };
  if (start && end) {
    put(beside("_volume_t1.vtu"), start->volume_start);
    put(beside("_volume_t2.vtu"), end->volume_end);
    put(beside("_surface_alpha_t1.vtu"), start->surface_alpha_start);
    put(beside("_surface_beta_t1.vtu"), start->surface_beta_start);
    put(beside("_surface_alpha_t2.vtu"), end->surface_alpha_end);
    put(beside("_surface_beta_t2.vtu"), end->surface_beta_end);
  }
  for (std::size_t i = 0; i < slices.size(); ++i)
    put(beside("_slice_" + slice_label(slices[i]) + ".vtu"), slice_meshes[i]);
}

nlohmann::json pieces_json(std::uint64_t iso_alpha_tets, std::uint64_t iso_beta_tets,
                           const BoundaryPieces& start, const BoundaryPieces& end,
                           std::uint64_t boundary_facets, std::uint64_t grid_facets,
                           std::uint64_t unclassified_facets) {
  return {{"iso_alpha_tets", iso_alpha_tets},
          {"iso_beta_tets", iso_beta_tets},
          {"volume_t1_tets", start.volume_start.tets.size()},
          {"volume_t2_tets", end.volume_end.tets.size()},
          {"surface_alpha_t1_triangles", start.surface_alpha_start.triangles.size()},
          {"surface_beta_t1_triangles", start.surface_beta_start.triangles.size()},
          {"surface_alpha_t2_triangles", end.surface_alpha_end.triangles.size()},
          {"surface_beta_t2_triangles", end.surface_beta_end.triangles.size()},
          {"boundary_facets", boundary_facets},
          {"grid_facets", grid_facets},
          {"unclassified_facets", unclassified_facets}};
}

nlohmann::json slice_json(double c, const std::filesystem::path& file, const TetMesh3& s,
                          const SliceStats& st) {
  return {{"time", c},
          {"file", file.string()},
          {"tets", s.tets.size()},
          {"volume", total_volume3(s)},
          {"degenerate_dropped", st.degenerate_dropped}};
}

// A 3-manifold in 4D as a piece of a collection: (x, y, z) world points, t and f per point.
Dataset iso_piece_dataset(const TetMesh4& m) {
  Dataset out;
  TetrahedralGrid tg;
  tg.points = world_points(m);
  tg.tets.reserve(m.tets.size());
  for (const auto& t : m.tets) tg.tets.push_back({t[0], t[1], t[2], t[3]});
  out.grid = std::move(tg);
  std::vector<double> t;
  t.reserve(m.points.size());
  for (const auto& p : m.points) t.push_back(p[3]);
  out.point_arrays.push_back({"t", 1, std::move(t)});
  out.point_arrays.push_back({"f", 1, m.f});
  return out;
}

// Removes what the run wrote when it fails before the end (nothing partial is left).
struct RemoveUnlessKept {
  std::vector<std::filesystem::path> files;
  bool keep = false;
  ~RemoveUnlessKept() {
    if (keep) return;
    std::error_code ec;
    for (const auto& f : files) std::filesystem::remove_all(f, ec);
  }
};

// Streamed (the default): every step pair is written to the .tv4, checked, cut into its
// boundary pieces (iso-alpha and iso-beta: one .vtu per pair in X_iso_alpha/, X_iso_beta/,
// indexed by a .pvd) and sliced where a slice falls in it, then dropped. What belongs to one
// step (the volumes and surfaces at t1 and t2, the slices) is held and written at the end.
Extraction extract_streamed(const ExtractArgs& a, const std::filesystem::path& out_path,
                            bool boundaries, const std::vector<double>& slices, bool validate,
                            ExtractOutputs& o) {
  keep_large_blocks_out_of_the_heap();
  Extraction x = prepare_extraction(a);
  check_slice_times(x.series, slices);
  const OutputNames beside{out_path.parent_path() / out_path.stem()};
  SimplexMeshStreamWriter writer(out_path);  // checks the output folder before any work
  std::unique_ptr<PieceCollectionWriter> iso_alpha, iso_beta;
  std::unique_ptr<PairBoundaryExtractor> extractor;
  const std::size_t last = x.series.step_count() - 1;
  if (boundaries) {
    iso_alpha = std::make_unique<PieceCollectionWriter>(beside("_iso_alpha.pvd"));
    iso_beta = std::make_unique<PieceCollectionWriter>(beside("_iso_beta.pvd"));
    extractor = std::make_unique<PairBoundaryExtractor>(x.context.grid, 0, last, a.alpha, a.beta);
  }
  const ExtractOptions eo = extract_options(a);
  std::vector<std::size_t> slice_step;
  for (double c : slices) slice_step.push_back(slice_pair_step(x.series, eo, c));
  std::vector<TetMesh3> slice_meshes(slices.size());
  std::vector<SliceStats> slice_stats(slices.size());
  BoundaryPieces start, end;  // the first pair's pieces at t1, the last pair's at t2
  std::uint64_t iso_alpha_tets = 0, iso_beta_tets = 0, boundary_facets = 0, grid_facets = 0,
                unclassified_facets = 0;
  const double t1 = x.series.time(0), t2 = x.series.time(last);
  double write_seconds = 0;
  PairVolumeSink per_pair;
  if (boundaries || !slices.empty())
    per_pair = [&](const PairVolume& pair) {
      if (extractor) {
        const PairBoundary& b = extractor->add(pair);
        const auto t_write = Clock::now();
        iso_alpha->add(iso_piece_dataset(b.pieces.iso_alpha));
        iso_beta->add(iso_piece_dataset(b.pieces.iso_beta));
        write_seconds += since(t_write);
        iso_alpha_tets += b.pieces.iso_alpha.tets.size();
        iso_beta_tets += b.pieces.iso_beta.tets.size();
        boundary_facets += b.pieces.boundary_facets;
        grid_facets += b.pieces.grid_facets;
        unclassified_facets += b.pieces.unclassified_facets;
        if (pair.step == 0) {
          start.volume_start = b.pieces.volume_start;
          start.surface_alpha_start = b.pieces.surface_alpha_start;
          start.surface_beta_start = b.pieces.surface_beta_start;
        }
        if (pair.step + 1 == last) {
          end.volume_end = b.pieces.volume_end;
          end.surface_alpha_end = b.pieces.surface_alpha_end;
          end.surface_beta_end = b.pieces.surface_beta_end;
        }
      }
      for (std::size_t i = 0; i < slices.size(); ++i)
        if (slice_step[i] == pair.step)
          slice_meshes[i] = slice_at_time(pair.mesh, slices[i], t1, t2, &slice_stats[i]);
    };
  stream_extraction(a, x, writer, validate, per_pair);
  extractor.reset();  // what it holds (the last pair's pieces) is not needed for the writes

  // Everything is computed: now the files appear (each atomically; all removed if one fails).
  const auto t_write = Clock::now();
  RemoveUnlessKept written;
  writer.finish();
  written.files.push_back(out_path);
  o.files.push_back(out_path.string());
  if (boundaries) {
    for (auto* w : {iso_alpha.get(), iso_beta.get()}) {
      w->finish();
      written.files.push_back(w->folder());
      written.files.push_back(w->folder().string() + ".pvd");
    }
    o.files.push_back(beside("_iso_alpha.pvd").string());
    o.files.push_back(beside("_iso_beta.pvd").string());
  }
  write_step_outputs(beside, boundaries ? &start : nullptr, boundaries ? &end : nullptr, slices,
                     slice_meshes, o, written.files);
  written.keep = true;
  o.write_seconds = write_seconds + since(t_write);
  if (boundaries)
    o.pieces = pieces_json(iso_alpha_tets, iso_beta_tets, start, end, boundary_facets,
                           grid_facets, unclassified_facets);
  for (std::size_t i = 0; i < slices.size(); ++i)
    o.slices.push_back(slice_json(slices[i], beside("_slice_" + slice_label(slices[i]) + ".vtu"),
                                  slice_meshes[i], slice_stats[i]));
  save_table_cache(a, x);
  return x;
}

// --in-memory: the whole volume held, its pieces and slices taken from it and written as one
// .vtu each (the reference the streamed run is tested against; its memory grows with the steps).
Extraction extract_in_memory(const ExtractArgs& a, const std::filesystem::path& out_path,
                             bool boundaries, const std::vector<double>& slices,
                             ExtractOutputs& o) {
  Extraction x = run_extraction(a);
  check_slice_times(x.series, slices);
  const auto t_write = Clock::now();
  write_simplex_mesh(out_path, x.mesh);
  o.files.push_back(out_path.string());
  const OutputNames beside{out_path.parent_path() / out_path.stem()};
  std::vector<std::filesystem::path> written;
  BoundaryPieces b;
  if (boundaries) {
    const BoundaryClassifier cls(x.context.grid, 0, x.series.step_count() - 1, a.alpha, a.beta);
    b = extract_boundary_pieces(x.mesh, cls);
    for (const auto& [suffix, m] : {std::pair{"_iso_alpha.vtu", &b.iso_alpha},
                                    std::pair{"_iso_beta.vtu", &b.iso_beta}}) {
      write_vtu(beside(suffix), *m);
      o.files.push_back(beside(suffix).string());
    }
    o.pieces = pieces_json(b.iso_alpha.tets.size(), b.iso_beta.tets.size(), b, b,
                           b.boundary_facets, b.grid_facets, b.unclassified_facets);
  }
  const double t1 = x.series.time(0), t2 = x.series.time(x.series.step_count() - 1);
  std::vector<TetMesh3> slice_meshes;
  for (double c : slices) {
    SliceStats st;
    slice_meshes.push_back(slice_at_time(x.mesh, c, t1, t2, &st));
    o.slices.push_back(slice_json(c, beside("_slice_" + slice_label(c) + ".vtu"),
                                  slice_meshes.back(), st));
  }
  write_step_outputs(beside, boundaries ? &b : nullptr, boundaries ? &b : nullptr, slices,
                     slice_meshes, o, written);
  o.write_seconds = since(t_write);
  return x;
}

int run_extract(const ExtractArgs& a, Context& ctx, const std::string& out, bool boundaries,
                const std::vector<double>& slices, bool in_memory, bool stats, bool json,
                bool validate) {
  namespace fs = std::filesystem;
  const fs::path out_path(out);
  if (out_path.extension() != ".tv4")
    throw InputError(out, "-o", "the 4-simplices are written as .tv4 (see extract_io.hpp)");
  // Streamed one step pair at a time (and checked so): flat memory over long series.
  ExtractOutputs o;
  Extraction x;
  if (in_memory && !a.blocks.empty())
    throw InputError("", "--blocks", "--in-memory holds the whole volume; --blocks streams it");
  if (in_memory) only_root_from_here(ctx);  // the whole-volume reference is not distributed
  if (in_memory) {
    x = extract_in_memory(a, out_path, boundaries, slices, o);
  } else if (boundaries || !slices.empty()) {
    x = extract_streamed(a, out_path, boundaries, slices, validate, o);
  } else {
    x = run_extraction_streaming(a, out_path, validate);
    o.files.push_back(out_path.string());
  }
  warn_if_empty_volume("extract", x.stats.simplices, a.alpha, a.beta);
  print_series_warnings("extract", x.series, ctx.common.quiet);
  const double t1 = x.series.time(0), t2 = x.series.time(x.series.step_count() - 1);
  // Streaming writes the .tv4 while extracting (inside the extraction's wall time); the pieces'
  // and slices' write time is counted.
  nlohmann::json report = {{"command", "extract"},
                           {"alpha", a.alpha},
                           {"beta", a.beta},
                           {"times", {t1, t2}},
                           {"stats", stats_json(x)},
                           {"files", o.files},
                           {"write_seconds", o.write_seconds},
                           {"streamed", !in_memory},
                           {"warnings", x.series.warnings()}};
  add_run_json(report, a);
  if (boundaries) report["boundaries"] = o.pieces;
  if (!slices.empty()) report["slices"] = o.slices;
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
  auto in_memory = std::make_shared<bool>(false);
  add_extract_options(sub, *a);
  sub->add_option("-o,--output", *out, "output .tv4 file (pieces and slices are written beside it)")
      ->required();
  sub->add_flag("--boundaries", *boundaries,
                "also write the isosurfaces in time (X_iso_alpha.pvd, X_iso_beta.pvd: one piece per "
                "step pair), the volumes at t1/t2 and the surface boundaries (X_*.vtu)");
  sub->add_option("--slice", *slices, "also write the slice at time c (any c in [t1, t2]; repeatable, or c1,c2,...)")
      ->delimiter(',');
  sub->add_flag("--stats", *stats, "print counts, cache figures and time per phase");
  sub->add_flag("--json", *json, "print the report as JSON on standard output");
  sub->add_flag("--no-validate", *no_validate, "skip the facet and orientation checks");
  // Hidden: the whole-volume reference the streamed pieces and slices are tested against.
  sub->add_flag("--in-memory", *in_memory,
                "hold the whole volume; pieces as one .vtu each (memory grows with the steps)")
      ->group("");
  ctx.add(sub, [=, &ctx] {
    resolve_interval(sub, a->alpha, a->beta, a->interval);
    a->progress = !ctx.common.quiet;
    set_up_runs(*a, ctx);
    return run_extract(*a, ctx, *out, *boundaries, *slices, *in_memory, *stats, *json,
                       !*no_validate);
  });
}

}  // namespace tviv::cli
