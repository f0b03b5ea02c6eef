// Notebook 5: consistency. The cross-cell validator on every real data set, and a gallery of
// what it catches on deliberately broken inputs (a dropped simplex, a flipped simplex, a cell
// triangulated with a different vertex order), and the mutation catalog's matrix "mutation x
// validator -> caught" (validate/mutations.hpp).
#include <algorithm>
#include <memory>

#include "notebook.hpp"
#include "tviv/core/derived_series.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/validate/consistency.hpp"
#include "tviv/validate/mutations.hpp"

using namespace tviv;
using namespace tviv::notebook;

namespace {

struct DataSet {
  std::string name;
  TimeSeries series;
  double alpha, beta;
};

std::string verdicts(const ConsistencyReport& r) {
  std::string s;
  for (const ConsistencyCheck& c : r.checks)
    s += c.name + (c.skipped ? " skipped" : (c.passed ? " ok" : " FAIL")) + "; ";
  return s;
}

std::string first_failure(const ConsistencyReport& r) {
  for (const ConsistencyCheck& c : r.checks)
    if (!c.passed && !c.skipped) return c.name + ": " + c.detail + (c.worst.empty() ? "" : " — worst: " + c.worst);
  return "-";
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse_options(argc, argv);
  Report report(options, "05_consistency", "Cross-cell consistency");
  std::vector<DataSet> sets;
  sets.push_back({"ramp (synthetic)", make_synthetic_series("ramp"), 8, 12});
  {
    SyntheticOptions o;
    o.dims = {12, 12, 12};
    sets.push_back({"blobs (synthetic, 3 steps)", make_synthetic_series("blobs", o), 20, 40});
  }
  if (report.has_data("viscous-fingers/data.csv")) {
    const TimeSeries vf = open_series({report.data("viscous-fingers/data.csv").string()});
    sets.push_back({"viscous fingers steps 1-2", vf.slice(0, 1), 20, 40});
    if (!options.quick) {
      sets.push_back({"viscous fingers steps 1-3", vf.slice(0, 2), 20, 40});
      sets.push_back({"viscous fingers 1-2 on a TetGen box",
                      sample_on_tetgen_mesh(vf.slice(0, 1), "box", 0.0005), 20, 40});
    }
  } else {
    report.skipped("viscous fingers (real data absent)");
  }
  if (report.has_data("plot3d-combustor/combq.bin")) {
    const std::string spec = report.data("plot3d-combustor/combxyz.bin").string() + "+" +
                             report.data("plot3d-combustor/combq.bin").string();
    report.text("The combustor is steady: its two steps are its density at t = 0 and the "
                "density x 1.05 at t = 1 (core/derived_series.hpp), a known time transformation.");
    SeriesOptions so;
    so.array = "density";
    const TimeSeries steady = open_series({spec}, so);
    const std::vector<double> v = steady.values(0);
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    const double a = *lo + 0.4 * (*hi - *lo), b = *lo + 0.6 * (*hi - *lo);
    sets.push_back({"combustor density (curvilinear), x (1 + 0.05 t)",
                    scaled_in_time(steady, 2, 0.05), a, b});
  } else {
    report.skipped("the combustor (real data absent)");
  }

  for (const char* f : {"tetra/tetraMesh.vtk", "tetra/tetra.vtu"}) {
    if (!report.has_data(f)) {
      report.skipped(std::string(f) + " (real data absent)");
      continue;
    }
    // Steady tetrahedral meshes: made time-varying the same known way as the combustor.
    const TimeSeries steady = open_series({report.data(f).string()});
    const std::vector<double> v = steady.values(0);
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    const double a = *lo + 0.4 * (*hi - *lo), b = *lo + 0.6 * (*hi - *lo);
    sets.push_back({std::string(f) + " (tetrahedral, real), x (1 + 0.05 t)",
                    scaled_in_time(steady, 2, 0.05), a, b});
  }

  report.heading("Real and synthetic data");
  std::vector<std::vector<std::string>> rows;
  for (const DataSet& d : sets) {
    const auto table3 = make_slice_table(d.series.grid());
    const auto t0 = std::chrono::steady_clock::now();
    const SimplexMesh4 mesh = extract_series(d.series, d.alpha, d.beta);
    const double extract_s = seconds_since(t0);
    ValidateOptions vo;
    vo.table3 = table3.get();
    vo.series = &d.series;
    vo.tetgen = !options.quick;
    const auto t1 = std::chrono::steady_clock::now();
    const ConsistencyReport r = validate_interval_volume(
        mesh, volume_context(d.series, 0, d.series.step_count() - 1, d.alpha, d.beta), vo);
    rows.push_back({d.name, "[" + fmt(d.alpha, 3) + ", " + fmt(d.beta, 3) + "]",
                    fmt_int(mesh.simplices.size()), fmt_int(r.facets.facets),
                    fmt_int(r.facets.interior), r.passed() ? "pass" : "**FAIL**", verdicts(r),
                    fmt(extract_s, 2), fmt(seconds_since(t1), 2)});
  }
  report.table({"data set", "interval", "4-simplices", "3-faces", "interior", "verdict", "checks",
                "extract s", "validate s"},
               rows);

  report.heading("Gallery: what the validator catches");
  report.text("Each row breaks the ramp's extracted volume in one way and runs the same "
              "validator. A validator that never fails is not trusted.");
  const TimeSeries ramp = make_synthetic_series("ramp");
  const GridTables tables4 = make_grid_tables(ramp.grid());
  const SimplexMesh4 good = extract_interval_volume(ramp, tables4.view(), interval_options(8, 12));
  const VolumeContext ctx = volume_context(ramp, 0, 1, 8, 12);
  ValidateOptions vo;
  vo.tetgen = false;
  std::vector<std::vector<std::string>> gallery;
  auto run = [&](const std::string& what, const SimplexMesh4& mesh) {
    const ConsistencyReport r = validate_interval_volume(mesh, ctx, vo);
    gallery.push_back({what, r.passed() ? "pass" : "caught", first_failure(r)});
  };
  run("unbroken", good);
  SimplexMesh4 dropped = good;
  dropped.simplices.erase(dropped.simplices.begin() + std::ptrdiff_t(dropped.simplices.size() / 2));
  dropped.simplex_cell.erase(dropped.simplex_cell.begin() + std::ptrdiff_t(dropped.simplex_cell.size() / 2));
  run("one simplex dropped", dropped);
  SimplexMesh4 flipped = good;
  std::swap(flipped.simplices[7][0], flipped.simplices[7][1]);
  run("one simplex flipped (two vertices swapped)", flipped);
  SimplexMesh4 moved = good;
  moved.simplices[11][4] = moved.simplices[11][4] == 0 ? 1 : moved.simplices[11][4] - 1;
  run("one simplex with a vertex replaced by another", moved);
  // A cell triangulated with another vertex order: its x-mirrored table entry mapped back (what
  // a table built without lexicographic insertion would give a neighbour).
  if (const auto r = retriangulate_cell_mirrored(good, ramp, 8, 12, *tables4.interval))
    run("one cell triangulated with another vertex order (cell " + std::to_string(r->cell) + ")",
        r->mesh);
  else
    gallery.push_back({"one cell triangulated with another vertex order", "not found",
                       "no cell of the ramp whose mirrored entry differs on its faces"});
  report.table({"input", "verdict", "first failing check, worst offender"}, gallery);

  report.heading("The mutation catalog: which validator catches which defect");
  report.text("Every mutation of the catalog (validate/mutations.hpp) applies one defect to a "
              "small built-in input and runs every validator of its stage (the same matrix as "
              "`tviv validate --mutations`; tests/validate/mutation_catalog_test.cpp asserts it "
              "against the expected one). **X** caught, . missed, blank: the validator does not "
              "read that stage's output.");
  const MutationMatrix matrix = run_mutation_matrix();
  std::string inputs;
  for (const std::string& i : matrix.inputs) inputs += "- " + i + "\n";
  report.text("Inputs:\n\n" + inputs);
  report.text(mutation_matrix_markdown(matrix));
  std::vector<std::vector<std::string>> described;
  for (const Mutation& m : mutation_catalog()) described.push_back({m.name, to_string(m.stage), m.description});
  report.table({"mutation", "stage", "defect"}, described);
  std::vector<std::vector<std::string>> columns;
  for (const MutationValidator& v : mutation_validators())
    columns.push_back({v.name, v.description, v.silent_reason.empty() ? "-" : v.silent_reason});
  report.table({"validator", "checks", "why it may catch none"}, columns);
  std::string verdict = matrix.passed() ? "Every mutation is caught by a validator, every validator catches one."
                                        : "Not yet complete:";
  for (const auto& u : matrix.uncaught_mutations()) verdict += " caught by none: " + u + ";";
  for (const auto& b : matrix.blind_validators()) verdict += " catches none: " + b + ";";
  for (const auto& b : matrix.baseline_failures) verdict += " fails a correct input: " + b + ";";
  report.text(verdict + " (" + fmt(matrix.seconds, 1) + " s)");
  report.write();
  return 0;
}
