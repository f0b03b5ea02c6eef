// Running one stress case through every classifier and validator (see stress.hpp).
#include <algorithm>
#include <cmath>

#include "tviv/validate/stress.hpp"

namespace tviv {

StressResult run_stress_case(const StressCase& c, const StressRunOptions& options) {
  StressResult r;
  r.family = c.family;
  const ProjectionFrame frame = make_projection_frame(c.options.direction);
  ProjectOptions full = c.options;
  full.structural_shortcut = false;
  ProjectStats stats;
  const auto with_shortcut = classify_simplices<FilteredExactKernel>(c.mesh, c.options, &stats);
  const auto filtered = classify_simplices<FilteredExactKernel>(c.mesh, full);
  const auto naive = classify_simplices<NaiveDoubleKernel>(c.mesh, full);
  r.simplices = stats.simplices;
  r.class_count = stats.class_count;
  r.shortcut_decided = stats.shortcut_decided;
  r.shortcut_differences = count_classification_differences(with_shortcut, filtered);
  r.naive_differences = count_classification_differences(naive, filtered);
  if (options.exact_constructions) {
    const auto exact = classify_simplices<ExactConstructionsKernel>(c.mesh, full);
    r.exact_differences = count_classification_differences(filtered, exact);
    for (std::size_t s = 0; s < exact.size(); ++s) {
      if (exact[s].cls == ProjectionClass::flat || filtered[s].cls != exact[s].cls) continue;
      const double e = std::abs(filtered[s].dt - exact[s].dt);
      r.max_dt_error = std::max(r.max_dt_error, e);
      if (exact[s].dt != 0)
        r.max_dt_relative_error = std::max(r.max_dt_relative_error, e / std::abs(exact[s].dt));
    }
  }
  const ThickTetMesh tets =
      decompose_simplices(c.mesh, frame, with_shortcut, Decomposition::table2, true);
  r.tets = tets.tets.size();
  r.reports.push_back(check_finite(tets));
  r.reports.push_back(check_simplex_volumes(c.mesh, tets, frame));
  r.reports.push_back(check_fibre_identity(c.mesh, tets, frame, options.fibre_samples, options.seed));
  r.reports.push_back(check_thick_vertices(c.mesh, tets, frame));
  if (!c.constant_cells.empty()) {
    r.reports.push_back(check_constant_thickness(c.mesh, tets, c.constant_cells,
                                                 options.samples_per_cell, options.seed));
    const ThickTetMesh t1 =
        decompose_simplices(c.mesh, frame, with_shortcut, Decomposition::table1, true);
    r.table1_fails_constant =
        !check_constant_thickness(c.mesh, t1, c.constant_cells, options.samples_per_cell,
                                  options.seed)
             .passed;
  }
  if (c.linear && frame.along_t()) {
    r.reports.push_back(check_linear_thickness(c.mesh, tets, *c.linear, options.samples_per_cell,
                                               options.seed));
    const ThickTetMesh t1 =
        decompose_simplices(c.mesh, frame, with_shortcut, Decomposition::table1, true);
    r.table1_fails_linear =
        !check_linear_thickness(c.mesh, t1, *c.linear, options.samples_per_cell, options.seed).passed;
  }
  r.passed = r.shortcut_differences == 0 && r.exact_differences == 0 &&
             (c.constant_cells.empty() || r.table1_fails_constant) &&
             (!c.linear || !frame.along_t() || r.table1_fails_linear);
  for (const auto& rep : r.reports) r.passed = r.passed && rep.passed;
  return r;
}

}  // namespace tviv
