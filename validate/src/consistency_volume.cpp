// Total volume against closed forms, and slices against the 3D table (consistency.hpp).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/slice.hpp"
#include "tviv/validate/consistency.hpp"

namespace tviv {

double halfspace_box_volume(const std::array<double, 4>& lo, const std::array<double, 4>& hi,
                            const std::array<double, 4>& g, double b) {
  double r = b;
  double fixed = 1.0;  // lengths of the axes the half-space does not depend on
  std::vector<double> a, len;
  for (int i = 0; i < 4; ++i) {
    const double L = hi[i] - lo[i];
    r -= g[i] * lo[i];
    if (g[i] == 0) {
      fixed *= L;
    } else if (g[i] > 0) {
      a.push_back(g[i]);
      len.push_back(L);
    } else {  // reflect the axis: g y = g L + |g| z
      r -= g[i] * L;
      a.push_back(-g[i]);
      len.push_back(L);
    }
  }
  const int m = static_cast<int>(a.size());
  if (m == 0) return r >= 0 ? fixed : 0.0;
  // vol{y in [0, L] : a . y <= r} = sum_S (-1)^|S| max(0, r - sum_S a_i L_i)^m / (m! prod a_i)
  double sum = 0.0, denominator = 1.0;
  for (int i = 0; i < m; ++i) denominator *= a[i] * double(i + 1);
  for (int mask = 0; mask < (1 << m); ++mask) {
    double shift = r;
    int bits = 0;
    for (int i = 0; i < m; ++i)
      if (mask >> i & 1) {
        shift -= a[i] * len[i];
        ++bits;
      }
    if (shift > 0) sum += (bits & 1 ? -1.0 : 1.0) * std::pow(shift, m);
  }
  return fixed * sum / denominator;
}

double linear_slab_volume(const std::array<double, 4>& lo, const std::array<double, 4>& hi,
                          const std::array<double, 4>& gradient, double offset, double alpha,
                          double beta) {
  return halfspace_box_volume(lo, hi, gradient, beta - offset) -
         halfspace_box_volume(lo, hi, gradient, alpha - offset);
}

ConsistencyCheck check_total_volume(const SimplexMesh4& mesh, double expected,
                                    double domain_volume, const std::string& what,
                                    double relative_tolerance) {
  ConsistencyCheck c;
  c.name = "volume";
  c.checked = mesh.simplices.size();
  const double total = total_volume4(mesh);
  const double error = std::abs(total - expected);
  // The tolerance is relative to the domain as well as to the expected value: a thin slab's
  // rounding scales with the simplices' size, not with the slab's small volume.
  const double tolerance = relative_tolerance * std::max(std::abs(expected), domain_volume);
  c.passed = error <= tolerance;
  c.failures = c.passed ? 0 : 1;
  c.worst_value = error;
  std::ostringstream d;
  d.precision(17);
  d << "total 4-volume " << total << " vs " << what << " " << expected << " (error " << error
    << ", tolerance " << tolerance << ")";
  c.detail = d.str();
  if (!c.passed) c.worst = "total 4-volume differs from " + what;
  return c;
}

ConsistencyCheck check_slice_at_step(const SimplexMesh4& mesh, const TimeSeries& series,
                                     std::size_t k, const VolumeContext& ctx,
                                     const IntervalTable& table3) {
  ConsistencyCheck c;
  c.name = "slice@" + std::to_string(k);
  const double time = ctx.times.at(k);
  SliceStats st;
  const TetMesh3 slice =
      slice_at_time(mesh, time, ctx.times.at(ctx.first_step), ctx.times.at(ctx.last_step), &st);
  const std::vector<double> values = series.values(k);
  const TetMesh3 direct =
      extract_interval_volume_3d(series.grid(), values, ctx.alpha, ctx.beta, table3, time);
  const double vs = total_volume3(slice), vd = total_volume3(direct);
  const auto box = grid_bounds(series.grid());
  double domain = 1.0;
  for (int a = 0; a < 3; ++a) domain *= box[1][a] - box[0][a];
  // Same triangulation of the same points (the 4-cube table restricted to its facet t = t_k is
  // the 3-cube table's placing triangulation), so only summation order differs: 1e-9 of the
  // domain is far above that rounding and far below one missing tetrahedron on these grids.
  const double tolerance = 1e-9 * std::max(std::abs(vd), domain);
  c.checked = slice.tets.size();
  c.passed = std::abs(vs - vd) <= tolerance;
  c.failures = c.passed ? 0 : 1;
  c.worst_value = std::abs(vs - vd);
  std::ostringstream d;
  d.precision(17);
  d << "slice at t = " << time << ": " << slice.tets.size() << " tets, volume " << vs
    << "; 3D table: " << direct.tets.size() << " tets, volume " << vd;
  c.detail = d.str();
  if (!c.passed) c.worst = "slice volume differs from the 3D interval volume at step " + std::to_string(k);
  return c;
}

VolumeContext volume_context(const TimeSeries& series, std::size_t first_step,
                             std::size_t last_step, double alpha, double beta) {
  VolumeContext ctx;
  ctx.grid = series.grid_ptr();
  for (std::size_t k = 0; k < series.step_count(); ++k) ctx.times.push_back(series.time(k));
  ctx.first_step = first_step;
  ctx.last_step = last_step;
  ctx.alpha = alpha;
  ctx.beta = beta;
  return ctx;
}

}  // namespace tviv
