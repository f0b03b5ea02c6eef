#include "tviv/geometry/preview.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "tviv/core/error.hpp"
#include "tviv/geometry/orientation_predicates.hpp"

namespace tviv {

SegmentStay segment_stay(double f0, double f1, double t0, double t1, double alpha, double beta) {
  SegmentStay s;
  const double dt = t1 - t0;
  double lo = 0, hi = 1;  // the segment's parameters s with alpha <= f0 + (f1 - f0) s <= beta
  if (f1 == f0) {
    if (!(alpha <= f0 && f0 <= beta)) return s;
  } else {
    double a = (alpha - f0) / (f1 - f0), b = (beta - f0) / (f1 - f0);
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
    if (!(lo < hi)) return s;
  }
  s.duration = dt * (hi - lo);
  s.moment = s.duration * (t0 + dt * 0.5 * (lo + hi));
  return s;
}

TimeInInterval time_in_interval(const TimeSeries& series, double alpha, double beta,
                                std::size_t first_step, std::size_t last_step) {
  if (!std::isfinite(alpha) || !std::isfinite(beta) || alpha > beta)
    throw InputError("", "--alpha/--beta", "expected finite alpha <= beta");
  const std::size_t last = std::min(last_step, series.step_count() ? series.step_count() - 1 : 0);
  if (series.step_count() < 2 || first_step >= last)
    throw InputError(series.step_count() ? series.step(0).source : "", "--steps",
                     "a preview needs at least two time steps");
  const auto nodes = static_cast<std::size_t>(node_count(series.grid()));
  TimeInInterval out;
  out.duration.assign(nodes, 0.0);
  out.mean_time.assign(nodes, 0.0);
  std::vector<double> moment(nodes, 0.0), entered(nodes, std::nan(""));
  out.first_time = series.time(first_step);
  out.last_time = series.time(last);
  std::vector<double> v0 = series.values(first_step);
  for (std::size_t k = first_step; k < last; ++k) {
    const std::vector<double> v1 = series.values(k + 1);
    const double t0 = series.time(k), t1 = series.time(k + 1);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nodes, 8192),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t n = r.begin(); n != r.end(); ++n) {
                          const SegmentStay s = segment_stay(v0[n], v1[n], t0, t1, alpha, beta);
                          out.duration[n] += s.duration;
                          moment[n] += s.moment;
                          if (std::isnan(entered[n]) && alpha <= v0[n] && v0[n] <= beta) entered[n] = t0;
                        }
                      });
    v0 = v1;
  }
  for (std::size_t n = 0; n < nodes; ++n)
    out.mean_time[n] = out.duration[n] > 0 ? moment[n] / out.duration[n]
                       : std::isnan(entered[n]) ? out.first_time
                                                : entered[n];
  return out;
}

ThickTetMesh preview_volume(const Grid& grid, const TimeInInterval& stay) {
  ThickTetMesh m;
  const Vec3 origin = position_origin(grid);
  m.origin = {origin[0], origin[1], origin[2]};
  const auto nodes = node_count(grid);
  if (stay.duration.size() != static_cast<std::size_t>(nodes))
    throw std::logic_error("preview_volume: durations do not match the grid's nodes");
  m.points.resize(static_cast<std::size_t>(nodes));
  for (std::int64_t n = 0; n < nodes; ++n)
    m.points[static_cast<std::size_t>(n)] = relative_node_position(grid, n, origin);
  m.t = stay.mean_time;
  m.dt = stay.duration;
  const bool hex = cell_kind(grid) == CellKind::Hexahedron;
  // Kuhn tetrahedra of the unit cube: 0, then one axis at a time, then 7 (bit j = axis j).
  static constexpr int kKuhn[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                                      {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};
  std::int64_t cell_nodes_buf[8];
  const std::int64_t cells = cell_count(grid);
  for (std::int64_t c = 0; c < cells; ++c) {
    const std::span<std::int64_t> cn(cell_nodes_buf, hex ? 8 : 4);
    cell_nodes(grid, c, cn);
    const int count = hex ? 6 : 1;
    for (int t = 0; t < count; ++t) {
      std::array<std::uint32_t, 4> tet{};
      for (int v = 0; v < 4; ++v)
        tet[v] = static_cast<std::uint32_t>(hex ? cn[kKuhn[t][v]] : cn[v]);
      const int o = orient3d(m.points[tet[0]], m.points[tet[1]], m.points[tet[2]], m.points[tet[3]]);
      if (o == 0) continue;
      if (o < 0) std::swap(tet[2], tet[3]);
      m.tets.push_back(tet);
      m.tet_class.push_back(0);
      m.tet_source.push_back(static_cast<std::uint32_t>(c));
    }
  }
  return m;
}

}  // namespace tviv
