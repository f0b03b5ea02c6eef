// tviv project: extract the 4D interval volume of a series, project its 4-simplices to 3D with
// exact classification, decompose them into tetrahedra carrying dt (Table 2, or the Table 1
// baseline), run the thickness validators and write the tetrahedra as .vtu.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "distributed.hpp"
#include "extraction.hpp"
#include "series_arg.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/io_vtk.hpp"
#include "tviv/core/progress.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/validate/thickness.hpp"

namespace tviv::cli {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct ProjectArgs {
  SeriesArgs series;
  double alpha = std::nan("");
  double beta = std::nan("");
  std::vector<double> interval;  // --interval A,B
  std::vector<double> direction{0, 0, 0, 1};
  bool table1 = false;
  std::string output;
  bool stats = false;
  bool json = false;
  std::string kernel = "filtered";
  bool no_shortcut = false;
  bool no_validate = false;
  int fibre_samples = 2000;
  int samples_per_cell = 4;
};

// The tetrahedra as a dataset: t, dt and f per point; per tet the paper's class number
// (integer: 0 flat, 1, 2, 3, 4, 5), the subclass telling 3(a) from 3(b) (integer: 1 = a, 2 = b,
// 0 otherwise; project.hpp "Class numbers in files") and the source 4-simplex (integer).
Dataset tets_dataset(const ThickTetMesh& tets, std::uint64_t source_offset) {
  Dataset out;
  TetrahedralGrid tg;
  tg.points = world_points(tets);  // the file carries world coordinates (meshes.hpp)
  tg.tets.reserve(tets.tets.size());
  for (const auto& t : tets.tets) tg.tets.push_back({t[0], t[1], t[2], t[3]});
  out.grid = std::move(tg);
  out.point_arrays.push_back({"t", 1, tets.t});
  out.point_arrays.push_back({"dt", 1, tets.dt});
  if (tets.f.size() == tets.points.size()) out.point_arrays.push_back({"f", 1, tets.f});
  DataArray cls{"class", 1, {}, true}, sub{"subclass", 1, {}, true}, src{"source_simplex", 1, {}, true};
  cls.values.reserve(tets.tets.size());
  sub.values.reserve(tets.tets.size());
  src.values.reserve(tets.tets.size());
  for (auto c : tets.tet_class) {
    cls.values.push_back(paper_class_number(static_cast<ProjectionClass>(c)));
    sub.values.push_back(paper_subclass(static_cast<ProjectionClass>(c)));
  }
  for (auto s : tets.tet_source) src.values.push_back(double(s + source_offset));
  out.cell_arrays.push_back(std::move(cls));
  out.cell_arrays.push_back(std::move(sub));
  out.cell_arrays.push_back(std::move(src));
  return out;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

int run_project(const ProjectArgs& a, const Context& ctx) {
  const CommonOptions& common = ctx.common;
  const auto distributed = distributed_run(ctx);
  check_interval(a.alpha, a.beta);
  if (a.direction.size() != 4)
    throw InputError("", "--direction", "expected four components x,y,z,t");
  const std::array<double, 4> dir{a.direction[0], a.direction[1], a.direction[2], a.direction[3]};
  const ProjectionFrame frame = make_projection_frame(dir);  // InputError on zero / NaN
  const bool streamed = ends_with(a.output, ".pvd");
  if (!streamed && !ends_with(a.output, ".vtu"))
    throw InputError(a.output, "-o",
                     "the output must be a .vtu file (one file) or a .pvd (one .vtu per step pair, "
                     "written as they come)");
  const ProjectionKernel kernel = parse_projection_kernel(canonical_kernel(a.kernel));

  const auto t_open = Clock::now();
  const TimeSeries series = open_series_arg(a.series);
  if (series.step_count() < 2)
    throw InputError(series.step_count() ? series.step(0).source : "", "--steps",
                     "projection needs at least two time steps, the series has " +
                         std::to_string(series.step_count()));
  const double open_seconds = since(t_open);

  // Checks the output folder before any work; removes its pieces unless finished.
  std::unique_ptr<PieceCollectionWriter> pieces;
  if (streamed) keep_large_blocks_out_of_the_heap();
  // Under mpirun a .pvd is projected, checked and written on every rank (distributed.hpp); one
  // .vtu is rank 0's (the ranks' pieces go to it through the stream).
  const bool every_rank = distributed && streamed;
  const bool records_checks = every_rank && !ctx.world->root();
  std::vector<RecordedCheck> recorded;
  std::uint64_t pieces_written = 0;
  if (every_rank) pieces = shared_piece_writer(*distributed, a.output, series.step_count() - 1);
  else if (streamed) pieces = std::make_unique<PieceCollectionWriter>(a.output);

  const GridTables tables = make_grid_tables(series.grid());
  const ExtractOptions eo = interval_options(a.alpha, a.beta);
  ProjectOptions po = projection_options(series.grid(), dir);
  po.decomposition = a.table1 ? Decomposition::table1 : Decomposition::table2;
  po.structural_shortcut = !a.no_shortcut;
  const bool compare_shortcut = !a.no_validate && po.structural_shortcut && frame.along_t() &&
                                kernel != ProjectionKernel::naive;

  // Every pair is projected, validated and written (or kept, for one .vtu) as it comes; the
  // validators' per-pair reports are merged (CheckReport merge_part).
  ExtractStats es;
  ProjectStats ps;
  ThickTetMesh all;  // one .vtu only
  std::vector<ThicknessReport> reports;
  std::uint64_t shortcut_differences = 0, simplex_base = 0;
  std::size_t constant_cells = 0;
  double sink_seconds = 0, validate_seconds = 0, write_seconds = 0;
  std::vector<ConstantCell> cells;
  auto merge = [&](std::size_t i, const ThicknessReport& r, std::int64_t offset) {
    if (records_checks) {  // rank 0 merges it, in pair order
      recorded.push_back({i, r, offset});
      return;
    }
    if (reports.size() <= i) reports.resize(i + 1);
    merge_part(reports[i], r, offset);
  };
  Progress progress("project", series.step_count() - 1, !common.quiet);
  stream_projection(
      series, tables, eo, po, kernel,
      [&](const ProjectedPair& p) {
        const auto t_sink = Clock::now();
        const SimplexMesh4& mesh = p.volume->mesh;
        // A rank's block begins after the simplices of the blocks before (distributed.hpp).
        if (p.volume->piece && p.volume->piece->start) simplex_base = p.volume->piece->start->simplices_before;
        if (!a.no_validate) {
          const auto t_validate = Clock::now();
          const auto offset = static_cast<std::int64_t>(simplex_base);
          merge(0, check_finite(p.tets), 0);
          merge(1, check_point_times(mesh, p.tets), 0);  // worst_index: the pair's own point
          merge(2, check_simplex_volumes(mesh, p.tets, frame), offset);
          // Samples per pair: the requested total spread over the pairs (at least one each).
          const int samples = a.fibre_samples > 0
                                  ? std::max<int>(1, int((a.fibre_samples + p.volume->pair_count - 1) /
                                                         p.volume->pair_count))
                                  : 0;
          merge(3, check_fibre_identity(mesh, p.tets, frame, samples, 1 + p.volume->step), 0);
          merge(4, check_thick_vertices(mesh, p.tets, frame), offset);
          if (frame.along_t()) {
            cells.clear();
            append_fully_inside_cells(series.grid(), p.volume->values0, p.volume->values1,
                                      p.volume->step,
                                      series.time(p.volume->step + 1) - series.time(p.volume->step),
                                      a.alpha, a.beta, cells);
            constant_cells += cells.size();
            if (!cells.empty())
              merge(5, check_constant_thickness(mesh, p.tets, cells, a.samples_per_cell,
                                                1 + p.volume->step),
                    0);
          }
          if (compare_shortcut) {
            ProjectOptions full = po;
            full.structural_shortcut = false;
            shortcut_differences += count_classification_differences(
                classify_simplices(mesh, po, ProjectionKernel::filtered),
                classify_simplices(mesh, full, ProjectionKernel::filtered));
          }
          validate_seconds += since(t_validate);
        }
        const auto t_write = Clock::now();
        if (pieces) pieces->add(tets_dataset(p.tets, simplex_base));
        else append_projected(all, p.tets, static_cast<std::uint32_t>(simplex_base));
        write_seconds += since(t_write);
        simplex_base += mesh.simplices.size();
        ++pieces_written;
        progress.advance();
        sink_seconds += since(t_sink);
      },
      &es, &ps, every_rank ? distributed->local_source() : piece_source(distributed));
  if (every_rank) {
    ProjectCounts mine{ps, shortcut_differences, constant_cells, pieces_written};
    gather_projection(*distributed, recorded, merge, mine);  // RankDone on ranks other than 0
    ps = mine.stats;
    shortcut_differences = mine.shortcut_differences;
    constant_cells = mine.constant_cells;
    pieces->set_pieces(series.step_count() - 1);
  }
  // Keep the report order stable (constant-thickness only where cells exist).
  reports.erase(std::remove_if(reports.begin(), reports.end(),
                               [](const ThicknessReport& r) { return r.name.empty(); }),
                reports.end());
  const double extract_seconds = es.total_seconds - sink_seconds;
  warn_if_empty_volume("project", ps.simplices, a.alpha, a.beta);
  print_series_warnings("project", series, common.quiet);

  const auto t_write = Clock::now();
  if (pieces) pieces->finish();
  else write_dataset(a.output, tets_dataset(all, 0));
  write_seconds += since(t_write);

  bool passed = shortcut_differences == 0;
  for (const auto& r : reports) passed = passed && r.passed;

  nlohmann::json hist = nlohmann::json::object();
  for (int k = 0; k < kProjectionClassCount; ++k)
    hist[std::string(projection_class_name(static_cast<ProjectionClass>(k)))] = ps.class_count[k];
  nlohmann::json j = {
      {"output", a.output},
      {"pieces", pieces ? pieces->pieces() : 0},
      {"alpha", a.alpha},
      {"beta", a.beta},
      {"steps", series.step_count()},
      {"direction", a.direction},
      {"decomposition", a.table1 ? "table1" : "table2"},
      {"kernel", canonical_kernel(a.kernel)},
      {"simplices_in", ps.simplices},
      {"tets_out", ps.tets},
      {"tets_per_simplex", ps.tets_per_simplex()},
      {"flat", ps.class_count[0]},
      {"class_histogram", hist},
      // What the .vtu's integer cell arrays hold (geometry/project.hpp "Class numbers in files").
      {"class_arrays",
       {{"class", "the paper's class number: 1, 2, 3, 4, 5 (3 for both 3(a) and 3(b))"},
        {"subclass", "1 for class 3(a), 2 for 3(b), 0 otherwise"}}},
      {"shortcut",
       {{"decided", ps.shortcut_decided},
        {"rejected", ps.shortcut_rejected},
        {"differences_from_predicates", shortcut_differences}}},
      {"orientation_calls", ps.orientation_calls},
      {"constant_cells", constant_cells},
      {"timings_seconds",
       {{"open", open_seconds},
        {"extract", extract_seconds},
        {"classify", ps.classify_seconds},
        {"decompose", ps.emit_seconds},
        {"validate", validate_seconds},
        {"write", write_seconds}}},
      {"validators", nlohmann::json::array()},
      {"passed", passed},
      {"warnings", series.warnings()}};
  for (const auto& r : reports) j["validators"].push_back(to_json(r));
  if (distributed) j["distributed"] = distributed->ranks_json();

  if (a.json) std::cout << j.dump(2) << "\n";
  if (a.stats) {
    std::ostringstream os;
    os << "simplices in      " << ps.simplices << "\n"
       << "tets out          " << ps.tets << " (" << ps.tets_per_simplex() << " per simplex)\n"
       << "classes          ";
    for (int k = 0; k < kProjectionClassCount; ++k)
      os << " " << projection_class_name(static_cast<ProjectionClass>(k)) << ":" << ps.class_count[k];
    os << "\nshortcut          " << ps.shortcut_decided << " decided, " << ps.shortcut_rejected
       << " rejected, " << shortcut_differences << " differences\n"
       << "time              extract " << extract_seconds << " s, classify "
       << ps.classify_seconds << " s, decompose " << ps.emit_seconds << " s, validate "
       << validate_seconds << " s\n";
    for (const auto& r : reports)
      os << "validator         " << r.name << ": " << (r.passed ? "pass" : "FAIL") << " ("
         << r.checked << " checked, " << r.failures << " failures, max relative error "
         << r.max_relative_error << ")\n";
    (a.json ? std::cerr : std::cout) << os.str();
  }
  if (!common.quiet && !passed) {
    for (const auto& r : reports)
      if (!r.passed)
        std::cerr << "tviv project: " << r.name << " check failed: " << r.worst << "\n";
    if (shortcut_differences)
      std::cerr << "tviv project: the structural shortcut differs from the predicates on "
                << shortcut_differences << " simplices\n";
  }
  return passed ? kExitOk : kExitCheckFailed;
}

}  // namespace

void register_project(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<ProjectArgs>();
  CLI::App* sub = app.add_subcommand(
      "project", "project the 4D interval volume to 3D tetrahedra carrying dt (.vtu)");
  add_series_options(sub, a->series);
  add_interval_options(sub, a->alpha, a->beta, a->interval);
  sub->add_option("--direction", a->direction, "projection direction x,y,z,t (default 0,0,0,1)")
      ->delimiter(',')
      ->expected(4);
  sub->add_flag("--table1", a->table1, "the paper's Table 1 decomposition (no dt; wrong baseline)");
  sub->add_option("-o,--output", a->output,
                  "output tetrahedra: .vtu (one file) or .pvd (one .vtu per step pair, streamed: "
                  "memory stays flat)")->required();
  sub->add_flag("--stats", a->stats, "print counts, timings and validator verdicts");
  sub->add_flag("--json", a->json, "print the report as JSON on standard output");
  sub->add_option("--kernel", a->kernel, kKernelHelp)->check(CLI::IsMember(kKernelNames));
  sub->add_flag("--no-shortcut", a->no_shortcut, "classify every simplex with the predicates");
  sub->add_flag("--no-validate", a->no_validate, "skip the thickness validators");
  sub->add_option("--fibre-samples", a->fibre_samples, "random points for the fibre identity")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--samples-per-cell", a->samples_per_cell,
                  "random points per fully-inside cell for the constant-thickness check")
      ->check(CLI::PositiveNumber);
  ctx.add(sub, [a, sub, &ctx] {
    resolve_interval(sub, a->alpha, a->beta, a->interval);
    return run_project(*a, ctx);
  });
}

}  // namespace tviv::cli
