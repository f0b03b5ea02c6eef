// The projected input points' time coordinate (thickness.hpp, check_point_times).
#include <cmath>
#include <sstream>

#include "tviv/validate/thickness.hpp"

namespace tviv {

ThicknessReport check_point_times(const SimplexMesh4& mesh, const ThickTetMesh& tets) {
  ThicknessReport r;
  r.name = "point-times";
  r.worst_kind = "point";
  if (tets.t.size() < mesh.points.size()) {
    r.passed = false;
    r.failures = 1;
    r.worst_ratio = INFINITY;
    r.worst = "the projection has " + std::to_string(tets.t.size()) + " point times for " +
              std::to_string(mesh.points.size()) + " 4D points";
    r.detail = "decompose_simplices keeps every 4D point, first";
    return r;
  }
  // Exact: t is copied, so any difference is a defect; the worst is the largest |difference|
  // (a NaN beats every number), the first of equals.
  double worst = -1;
  for (std::size_t i = 0; i < mesh.points.size(); ++i) {
    ++r.checked;
    const double want = mesh.points[i][3], got = tets.t[i];
    if (got == want) continue;
    ++r.failures;
    const double error = std::isnan(got - want) ? INFINITY : std::abs(got - want);
    if (error > worst) {
      worst = error;
      r.worst_index = static_cast<std::int64_t>(i);
      r.worst_value = error;
      std::ostringstream os;
      os.precision(17);
      os << "point " << i << " has t " << got << " instead of its 4D point's " << want;
      r.worst = os.str();
    }
  }
  r.passed = r.failures == 0;
  r.worst_ratio = r.passed ? 0.0 : INFINITY;  // the bound is zero: t is copied, not computed
  r.detail = "t of the projected 4D points against their time coordinate (bit for bit); the "
             "constructed points' t is the mean of their fibre ends, not checked";
  return r;
}

}  // namespace tviv
