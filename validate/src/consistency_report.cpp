// Running every consistency check on one extracted volume (consistency.hpp).
#include <sstream>
#include <stdexcept>

#include "tviv/geometry/boundary.hpp"
#include "tviv/validate/consistency.hpp"

namespace tviv {

bool ConsistencyReport::passed() const {
  for (const auto& c : checks)
    if (!c.passed) return false;
  return true;
}

const ConsistencyCheck* ConsistencyReport::find(const std::string& name) const {
  for (const auto& c : checks)
    if (c.name == name) return &c;
  return nullptr;
}

std::string ConsistencyReport::summary() const {
  std::ostringstream os;
  for (const auto& c : checks) {
    os << (c.skipped ? "skip" : c.passed ? "pass" : "FAIL") << "  " << c.name << ": " << c.detail;
    if (!c.passed && !c.worst.empty()) {
      os << "; worst: " << c.worst;
      if (c.worst_cell >= 0) os << " (space-time cell " << c.worst_cell << ")";
    }
    os << "\n";
  }
  return os.str();
}

ConsistencyReport validate_interval_volume(const SimplexMesh4& mesh, const VolumeContext& ctx,
                                           const ValidateOptions& options, const FacetCheckForm& form) {
  ConsistencyReport r;
  r.simplices = mesh.simplices.size();
  r.vertices = mesh.points.size();
  const BoundaryClassifier classifier(ctx.grid, ctx.first_step, ctx.last_step, ctx.alpha, ctx.beta);
  if (options.facets) {
    if (form.table && !form.exhaustive) {
      const TimeSeries* series = form.series ? form.series : options.series;
      if (!series) throw std::logic_error("validate_interval_volume: the certificate needs the step values");
      r.checks.push_back(check_facets_certified(mesh, ctx, classifier, *form.table, *series, &r.facets));
    } else {
      r.checks.push_back(check_facets(mesh, classifier, &r.facets));
    }
  }
  if (options.orientations) r.checks.push_back(check_simplex_orientations(mesh, ctx, &r.volumes));
  if (options.expected_volume) {
    const auto box = grid_bounds(*ctx.grid);
    double domain = ctx.times.at(ctx.last_step) - ctx.times.at(ctx.first_step);
    for (int a = 0; a < 3; ++a) domain *= box[1][a] - box[0][a];
    r.checks.push_back(check_total_volume(mesh, *options.expected_volume, domain,
                                          options.expected_volume_what));
  }
  if (options.table3 && options.series) {
    r.checks.push_back(check_slice_at_step(mesh, *options.series, ctx.first_step, ctx, *options.table3));
    r.checks.push_back(check_slice_at_step(mesh, *options.series, ctx.last_step, ctx, *options.table3));
  }
  add_end_step_checks(r, mesh, mesh, ctx, classifier, options);
  return r;
}

void add_end_step_checks(ConsistencyReport& r, const SimplexMesh4& first, const SimplexMesh4& last,
                         const VolumeContext& ctx, const BoundaryClassifier& classifier,
                         const ValidateOptions& options) {
  if (!options.tetgen) return;
  const BoundaryPieces start = extract_boundary_pieces(first, classifier);
  const BoundaryPieces end = &last == &first ? BoundaryPieces{} : extract_boundary_pieces(last, classifier);
  const BoundaryPieces& at_end = &last == &first ? start : end;
  r.checks.push_back(check_surface_self_intersections(start.surface_alpha_start, "alpha@t1"));
  r.checks.push_back(check_surface_self_intersections(start.surface_beta_start, "beta@t1"));
  r.checks.push_back(check_surface_self_intersections(at_end.surface_alpha_end, "alpha@t2"));
  r.checks.push_back(check_surface_self_intersections(at_end.surface_beta_end, "beta@t2"));
  if (options.surfaces)
    r.checks.push_back(check_boundary_surfaces(start, at_end, *ctx.grid, ctx.alpha, ctx.beta));
}

}  // namespace tviv
