#include "tviv/geometry/volume_bounds.hpp"

#include <algorithm>
#include <variant>
#include <vector>

#include "tviv/core/error.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/table_entry.hpp"

namespace tviv {

void VolumeBox::add(const std::array<double, 3>& p) {
  for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
}

namespace {

// The spatial edges of the grid's cells, each once for structured grids (axis neighbours), and
// the six edges of every tetrahedron for tetrahedral grids (shared edges repeat: harmless for a
// box). Calls edge(a, b) with a < b.
template <class Edge>
void for_each_spatial_edge(const Grid& grid, Edge&& edge) {
  if (const auto* tg = std::get_if<TetrahedralGrid>(&grid)) {
    static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    for (const auto& t : tg->tets)
      for (const auto& e : kEdges) edge(std::min(t[e[0]], t[e[1]]), std::max(t[e[0]], t[e[1]]));
    return;
  }
  const Index3 d = grid_dims(grid);
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i) {
        const std::int64_t n = structured_node(d, i, j, k);
        if (i + 1 < d[0]) edge(n, structured_node(d, i + 1, j, k));
        if (j + 1 < d[1]) edge(n, structured_node(d, i, j + 1, k));
        if (k + 1 < d[2]) edge(n, structured_node(d, i, j, k + 1));
      }
}

}  // namespace

VolumeBox interval_volume_box(const TimeSeries& series, double alpha, double beta,
                              const ProjectionFrame& frame, std::size_t first_step,
                              std::size_t last_step) {
  if (series.step_count() == 0) return {};
  last_step = std::min(last_step, series.step_count() - 1);
  const Grid& grid = series.grid();
  const Vec3 origin = position_origin(grid);
  const auto nodes = static_cast<std::size_t>(node_count(grid));
  std::vector<Vec3> x(nodes);
  for (std::size_t n = 0; n < nodes; ++n) x[n] = relative_node_position(grid, std::int64_t(n), origin);

  VolumeBox rel;  // of the projected relative points
  auto add4 = [&](const std::array<double, 4>& p) { rel.add(frame.project(p)); };
  // The crossing on the edge from space-time point a (value fa) to b (fb), a the lower node, as
  // extraction's add_point computes it.
  auto add_crossing = [&](const std::array<double, 4>& pa, double fa, const std::array<double, 4>& pb,
                          double fb, double iso) {
    const double s = edge_parameter(fa, fb, iso);
    std::array<double, 4> p;
    for (int c = 0; c < 4; ++c) p[c] = pa[c] == pb[c] ? pa[c] : pa[c] + s * (pb[c] - pa[c]);
    add4(p);
  };
  auto add_edge = [&](const std::array<double, 4>& pa, double fa, const std::array<double, 4>& pb,
                      double fb) {
    const int da = interval_digit(fa, alpha, beta), db = interval_digit(fb, alpha, beta);
    if (da == db) return;
    if (std::min(da, db) == 0) add_crossing(pa, fa, pb, fb, alpha);
    if (std::max(da, db) == 2) add_crossing(pa, fa, pb, fb, beta);
  };
  auto at = [&](std::size_t n, double t) { return std::array<double, 4>{x[n][0], x[n][1], x[n][2], t}; };

  std::vector<double> previous;
  for (std::size_t k = first_step; k <= last_step; ++k) {
    const std::vector<double> f = series.values(k);
    const double t = series.time(k);
    for (std::size_t n = 0; n < nodes; ++n)
      if (interval_digit(f[n], alpha, beta) == 1) add4(at(n, t));
    for_each_spatial_edge(grid, [&](std::int64_t a, std::int64_t b) {
      add_edge(at(std::size_t(a), t), f[std::size_t(a)], at(std::size_t(b), t), f[std::size_t(b)]);
    });
    if (k > first_step) {
      const double t0 = series.time(k - 1);
      for (std::size_t n = 0; n < nodes; ++n) add_edge(at(n, t0), previous[n], at(n, t), f[n]);
    }
    previous = f;
  }
  // A single step is no space-time volume.
  if (last_step <= first_step || rel.empty()) return {};
  const std::array<double, 3> o = frame.project({origin[0], origin[1], origin[2], 0.0});
  VolumeBox world;
  for (int k = 0; k < 3; ++k) world.lo[k] = o[k] + rel.lo[k], world.hi[k] = o[k] + rel.hi[k];
  return world;
}

}  // namespace tviv
