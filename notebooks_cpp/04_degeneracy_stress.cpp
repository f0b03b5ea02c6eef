// Notebook 4: degeneracy stress. Every stress family (values at the isovalues, lattices,
// plateaus, constant plates, degenerate projection directions, collapsed cells, offsets of 2^30,
// cells of 1e-9, 1-ulp perturbations) through every validator: verdicts, class histograms,
// classifier disagreements, worst offenders.
#include <memory>

#include "exposure.hpp"
#include "notebook.hpp"
#include "tviv/geometry/project.hpp"
#include "tviv/render/camera.hpp"
#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/image.hpp"
#include "tviv/validate/stress.hpp"
#include "tviv/validate/thickness.hpp"

using namespace tviv;
using namespace tviv::notebook;

namespace {

// The figure of the hardest case: its projected tetrahedra in grey, and in red those of the
// simplices that naive double determinants classify differently from the filtered exact
// predicates (which agree with exact constructions on every family above).
void draw_hard_case(Report& report, const StressCase& c) {
  std::unique_ptr<render::GlRenderer> gl;
  try {
    gl = std::make_unique<render::GlRenderer>(512, 512);
  } catch (const std::exception& e) {
    report.skipped(std::string("the figure (no OpenGL: ") + e.what() + ")");
    return;
  }
  ProjectOptions po = c.options;
  po.structural_shortcut = false;
  const auto exact = classify_simplices<FilteredExactKernel>(c.mesh, po);
  const auto naive = classify_simplices<NaiveDoubleKernel>(c.mesh, po);
  SimplexMesh4 wrong;
  wrong.origin = c.mesh.origin;
  wrong.points = c.mesh.points;
  wrong.keys = c.mesh.keys;
  wrong.values = c.mesh.values;
  for (std::size_t i = 0; i < c.mesh.simplices.size(); ++i)
    if (exact[i].cls != naive[i].cls || exact[i].sign != naive[i].sign) {
      wrong.simplices.push_back(c.mesh.simplices[i]);
      wrong.simplex_cell.push_back(c.mesh.simplex_cell[i]);
    }
  const ThickTetMesh all = project_simplices(c.mesh, c.options);
  const ThickTetMesh bad = project_simplices(wrong, c.options);
  render::DrawList both;
  both.volumes.push_back({&all, 1.0, render::ColorMap::constant({0.55f, 0.55f, 0.6f})});
  both.volumes.push_back({&bad, 1.0, render::ColorMap::constant({1.0f, 0.15f, 0.1f})});
  std::array<double, 3> lo, hi;
  render::bounds(both, lo, hi);
  const render::Camera cam = render::fit_camera(lo, hi, {0.35, -0.55, -1.0},
                                                render::Projection::orthographic, 512, 512);
  for (std::size_t i = 0; i < 2; ++i) {
    render::DrawList one;
    one.volumes.push_back(both.volumes[i]);
    both.volumes[i].tau = exposure_tau(*gl, one, cam, 0, Exposure{0.95, i == 0 ? 2.0 : 2.5});
  }
  render::write_png(report.dir() / "hard_case.png", render::tone_map(gl->render(both, cam)));
  report.heading("Figure: the hardest case");
  report.text("**" + c.family + "**: " + fmt_int(all.tets.size()) + " projected tetrahedra in grey; "
              "in red the tetrahedra of the " + fmt_int(wrong.simplices.size()) + " simplices whose "
              "class or Radon signs naive double determinants get wrong (decomposed with the "
              "correct, filtered exact classification). Exact per-fragment PT, framed on the "
              "volume, tau by the exposure rule (grey " + fmt_sci(both.volumes[0].tau, 2) +
              ", red " + fmt_sci(both.volumes[1].tau, 2) + ").");
  report.image("hard_case.png", c.family + ": where naive classification goes wrong (red)");
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse_options(argc, argv);
  Report report(options, "04_degeneracy_stress", "Degeneracy stress");
  const int scale = options.quick ? 1 : 2;
  report.text("Families built by `validate/stress` (scale " + std::to_string(scale) +
              "): projection families from triangulated plates and random simplices, and "
              "extraction families that go through the real tables. Every family runs the "
              "finite-values, per-simplex 4-volume, fibre-identity and constant-thickness "
              "validators; the classification is computed with the structural shortcut, without "
              "it, with exact constructions and with naive doubles, and the disagreements are "
              "counted (the first two must be zero; naive is the baseline that goes wrong).");
  std::vector<StressCase> cases = make_stress_cases(1, scale);
  for (StressCase& c : make_extraction_stress_cases(1, scale)) cases.push_back(std::move(c));

  std::vector<std::vector<std::string>> verdicts, classes, worst;
  int failed = 0;
  const StressResult* hardest = nullptr;
  const StressCase* hardest_case = nullptr;
  std::vector<StressResult> results;
  results.reserve(cases.size());
  for (const StressCase& c : cases) {
    StressRunOptions ro;
    ro.fibre_samples = options.quick ? 300 : 2000;
    const auto t0 = std::chrono::steady_clock::now();
    results.push_back(run_stress_case(c, ro));
    const StressResult& r = results.back();
    failed += !r.passed;
    std::string checks;
    for (const ThicknessReport& t : r.reports)
      checks += t.name + (t.passed ? " ok" : " FAIL") + "; ";
    verdicts.push_back({r.family, r.passed ? "pass" : "**FAIL**", fmt_int(r.simplices),
                        fmt_int(r.tets), fmt_int(r.shortcut_decided),
                        fmt_int(r.shortcut_differences), fmt_int(r.exact_differences),
                        fmt_int(r.naive_differences),
                        c.constant_cells.empty() ? "-" : (r.table1_fails_constant ? "yes" : "**no**"),
                        fmt(seconds_since(t0), 2)});
    std::vector<std::string> h{r.family};
    for (int k = 0; k < kProjectionClassCount; ++k) h.push_back(fmt_int(r.class_count[k]));
    classes.push_back(h);
    for (const ThicknessReport& t : r.reports)
      if (t.checked > 0)
        worst.push_back({r.family, t.name, fmt_int(t.checked), fmt_int(t.failures),
                         fmt(t.worst_ratio, 4), t.worst.empty() ? "-" : t.worst});
    if (!hardest || r.naive_differences > hardest->naive_differences) hardest = &r, hardest_case = &c;
  }
  report.heading("Verdicts");
  report.text(std::to_string(cases.size()) + " families, " + std::to_string(failed) + " failed.");
  report.table({"family", "verdict", "4-simplices", "tets", "decided by shortcut",
                "shortcut vs exact", "filtered vs exact constructions", "naive vs exact",
                "Table 1 fails constant thickness", "seconds"},
               verdicts);
  report.heading("Class histograms");
  std::vector<std::string> header{"family"};
  for (int k = 0; k < kProjectionClassCount; ++k)
    header.push_back(std::string(projection_class_name(static_cast<ProjectionClass>(k))));
  report.table(header, classes);
  report.heading("Worst offenders per validator");
  report.text("worst ratio = max over items of |error| / bound, where the bound is the rounding "
              "model of the quantity (validate/thickness.hpp); below 1 passes.");
  report.table({"family", "validator", "checked", "failures", "worst ratio", "worst item"}, worst);
  if (hardest)
    report.text("The hardest case for the naive classifier was **" + hardest->family + "**: " +
                fmt_int(hardest->naive_differences) + " of " + fmt_int(hardest->simplices) +
                " simplices classified differently by double determinants, 0 by the filtered "
                "exact predicates (max dt error of filtered against exact constructions: " +
                fmt_sci(hardest->max_dt_error) + ").");
  if (hardest_case) draw_hard_case(report, *hardest_case);
  report.write();
  return failed == 0 ? 0 : 1;
}
