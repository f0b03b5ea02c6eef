// tviv project: extract the 4D interval volume of a series, project its 4-simplices to 3D with
// exact classification, decompose them into tetrahedra carrying dt (Table 2, or the Table 1
// baseline), run the thickness validators and write the tetrahedra as .vtu.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "series_arg.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "tviv/geometry/project.hpp"
#include "tviv/validate/thickness.hpp"

namespace tviv::cli {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct ProjectArgs {
  SeriesArgs series;
  double alpha = std::nan("");
  double beta = std::nan("");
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

int run_project(const ProjectArgs& a, const CommonOptions& common) {
  check_interval(a.alpha, a.beta);
  if (a.direction.size() != 4)
    throw InputError("", "--direction", "expected four components x,y,z,t");
  const std::array<double, 4> dir{a.direction[0], a.direction[1], a.direction[2], a.direction[3]};
  const ProjectionFrame frame = make_projection_frame(dir);  // InputError on zero / NaN
  if (a.output.empty() || a.output.size() < 4 || a.output.substr(a.output.size() - 4) != ".vtu")
    throw InputError(a.output, "-o", "the output must be a .vtu file");

  const auto t_open = Clock::now();
  const TimeSeries series = open_series_arg(a.series);
  if (series.step_count() < 2)
    throw InputError(series.step_count() ? series.step(0).source : "", "--steps",
                     "projection needs at least two time steps, the series has " +
                         std::to_string(series.step_count()));
  const double open_seconds = since(t_open);

  const auto t_extract = Clock::now();
  const CellKind kind = cell_kind(series.grid());
  auto table = make_interval_table(kind == CellKind::Hexahedron ? make_cube(4)
                                                                : make_prism(make_simplex(3)));
  ExtractTables tables;
  (kind == CellKind::Hexahedron ? tables.cube4 : tables.prism) = table.get();
  ExtractOptions eo;
  eo.alpha = a.alpha;
  eo.beta = a.beta;
  ExtractStats es;
  const SimplexMesh4 mesh = extract_interval_volume(series, tables, eo, &es);
  const double extract_seconds = since(t_extract);
  warn_if_empty_volume("project", mesh.simplices.size(), a.alpha, a.beta);

  ProjectOptions po;
  po.direction = dir;
  po.decomposition = a.table1 ? Decomposition::table1 : Decomposition::table2;
  po.structural_shortcut = !a.no_shortcut;
  po.spatial_node_count = static_cast<std::uint64_t>(node_count(series.grid()));
  ProjectStats ps;
  ThickTetMesh tets;
  if (a.kernel == "filtered")
    tets = project_simplices<FilteredExactKernel>(mesh, po, &ps);
  else if (a.kernel == "exact")
    tets = project_simplices<ExactConstructionsKernel>(mesh, po, &ps);
  else
    tets = project_simplices<NaiveDoubleKernel>(mesh, po, &ps);

  std::vector<ThicknessReport> reports;
  std::uint64_t shortcut_differences = 0;
  const auto t_validate = Clock::now();
  std::size_t constant_cells = 0;
  if (!a.no_validate) {
    reports.push_back(check_finite(tets));
    reports.push_back(check_simplex_volumes(mesh, tets, frame));
    reports.push_back(check_fibre_identity(mesh, tets, frame, a.fibre_samples));
    reports.push_back(check_thick_vertices(mesh, tets, frame));
    if (frame.along_t()) {
      const auto cells = fully_inside_cells(series, a.alpha, a.beta);
      constant_cells = cells.size();
      if (!cells.empty())
        reports.push_back(check_constant_thickness(mesh, tets, cells, a.samples_per_cell));
    }
    if (po.structural_shortcut && frame.along_t() && a.kernel != "naive") {
      ProjectOptions full = po;
      full.structural_shortcut = false;
      shortcut_differences = count_classification_differences(
          classify_simplices<FilteredExactKernel>(mesh, po),
          classify_simplices<FilteredExactKernel>(mesh, full));
    }
  }
  const double validate_seconds = since(t_validate);

  const auto t_write = Clock::now();
  Dataset out;
  TetrahedralGrid tg;
  tg.points = world_points(tets);  // the file carries world coordinates (meshes.hpp)
  tg.tets.reserve(tets.tets.size());
  for (const auto& t : tets.tets) tg.tets.push_back({t[0], t[1], t[2], t[3]});
  out.grid = std::move(tg);
  out.point_arrays.push_back({"t", 1, tets.t});
  out.point_arrays.push_back({"dt", 1, tets.dt});
  DataArray cls{"class", 1, {}}, src{"source_simplex", 1, {}};
  cls.values.reserve(tets.tets.size());
  for (auto c : tets.tet_class) cls.values.push_back(c);
  for (auto s : tets.tet_source) src.values.push_back(s);
  out.cell_arrays.push_back(std::move(cls));
  out.cell_arrays.push_back(std::move(src));
  write_dataset(a.output, out);
  const double write_seconds = since(t_write);

  bool passed = shortcut_differences == 0;
  for (const auto& r : reports) passed = passed && r.passed;

  nlohmann::json hist = nlohmann::json::object();
  for (int k = 0; k < kProjectionClassCount; ++k)
    hist[std::string(projection_class_name(static_cast<ProjectionClass>(k)))] = ps.class_count[k];
  nlohmann::json j = {
      {"output", a.output},
      {"alpha", a.alpha},
      {"beta", a.beta},
      {"steps", series.step_count()},
      {"direction", a.direction},
      {"decomposition", a.table1 ? "table1" : "table2"},
      {"kernel", a.kernel},
      {"simplices_in", ps.simplices},
      {"tets_out", ps.tets},
      {"tets_per_simplex", ps.tets_per_simplex()},
      {"flat", ps.class_count[0]},
      {"class_histogram", hist},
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
      {"passed", passed}};
  for (const auto& r : reports) j["validators"].push_back(to_json(r));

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
  sub->add_option("--alpha", a->alpha, "lower isovalue")->required();
  sub->add_option("--beta", a->beta, "upper isovalue (alpha <= beta)")->required();
  sub->add_option("--direction", a->direction, "projection direction x,y,z,t (default 0,0,0,1)")
      ->delimiter(',')
      ->expected(4);
  sub->add_flag("--table1", a->table1, "the paper's Table 1 decomposition (no dt; wrong baseline)");
  sub->add_option("-o,--output", a->output, "output tetrahedra (.vtu)")->required();
  sub->add_flag("--stats", a->stats, "print counts, timings and validator verdicts");
  sub->add_flag("--json", a->json, "print the report as JSON on standard output");
  sub->add_option("--kernel", a->kernel, "classifier: filtered (default), exact, naive")
      ->check(CLI::IsMember({"filtered", "exact", "naive"}));
  sub->add_flag("--no-shortcut", a->no_shortcut, "classify every simplex with the predicates");
  sub->add_flag("--no-validate", a->no_validate, "skip the thickness validators");
  sub->add_option("--fibre-samples", a->fibre_samples, "random points for the fibre identity")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--samples-per-cell", a->samples_per_cell,
                  "random points per fully-inside cell for the constant-thickness check")
      ->check(CLI::PositiveNumber);
  ctx.add(sub, [a, &ctx] { return run_project(*a, ctx.common); });
}

}  // namespace tviv::cli
