// Exact orientation of every 4-simplex (consistency.hpp). The one translation unit with CGAL's
// dD kernel in validate/.
#include <CGAL/Epick_d.h>

#include <sstream>

#include "tviv/geometry/extract.hpp"
#include "tviv/validate/consistency.hpp"

namespace tviv {

namespace {
using K = CGAL::Epick_d<CGAL::Dimension_tag<4>>;

CGAL::Orientation orient(const K& k, const std::array<std::array<double, 4>, 5>& p) {
  std::array<K::Point_d, 5> q;
  for (int i = 0; i < 5; ++i) q[i] = K::Point_d(p[i].begin(), p[i].end());
  return k.orientation_d_object()(q.begin(), q.end());
}
}  // namespace

ConsistencyCheck check_simplex_orientations(const SimplexMesh4& mesh, const VolumeContext& ctx,
                                            VolumeCounts* counts_out) {
  ConsistencyCheck c;
  c.name = "orientations";
  VolumeCounts n;
  const K k;
  // det(p1 - p0, ..., p4 - p0) > 0 for the standard simplex: CGAL's sign for it is "positive".
  std::array<std::array<double, 4>, 5> ref{};
  for (int i = 1; i < 5; ++i) ref[i][i - 1] = 1.0;
  const CGAL::Orientation positive = orient(k, ref);
  const std::int64_t nodes = ctx.grid ? node_count(*ctx.grid) : 0;
  auto node_point = [&](SpaceTimeNode id) {
    const Vec3 x = node_position(*ctx.grid, static_cast<std::int64_t>(id % static_cast<SpaceTimeNode>(nodes)));
    return std::array<double, 4>{x[0], x[1], x[2],
                                 ctx.times.at(static_cast<std::size_t>(id / static_cast<SpaceTimeNode>(nodes)))};
  };
  for (std::size_t s = 0; s < mesh.simplices.size(); ++s) {
    std::array<std::array<double, 4>, 5> p;
    for (int i = 0; i < 5; ++i) p[i] = mesh.points[mesh.simplices[s][i]];
    const CGAL::Orientation o = orient(k, p);
    const double vol = simplex_volume4(p[0], p[1], p[2], p[3], p[4]);
    n.total += vol;
    if (o == positive) {
      ++n.positive;
      continue;
    }
    if (o != CGAL::ZERO) {
      ++n.inverted;
      if (c.failures == 0 && (c.worst_simplex < 0 || vol < c.worst_value)) {
        c.worst = "most inverted simplex " + std::to_string(s) + " (signed 4-volume " +
                  std::to_string(vol) + ")";
        c.worst_simplex = static_cast<std::int64_t>(s);
        c.worst_cell =
            s < mesh.simplex_cell.size() ? static_cast<std::int64_t>(mesh.simplex_cell[s]) : -1;
        c.worst_value = vol;
      }
      continue;
    }
    ++n.zero;
    // Forced by the data: two coincident points, a crossing at a grid node, or a node whose
    // value equals alpha (it lies on the level set with the alpha crossings around it).
    bool forced = false;
    for (int i = 0; i < 5 && !forced; ++i)
      for (int j = i + 1; j < 5 && !forced; ++j) forced = p[i] == p[j];
    for (int i = 0; i < 5 && !forced && ctx.grid; ++i) {
      const VertexKey& key = mesh.keys[mesh.simplices[s][i]];
      if (!key.is_node()) forced = p[i] == node_point(key.a) || p[i] == node_point(key.b);
    }
    for (int i = 0; i < 5 && !forced; ++i) {
      const std::uint32_t v = mesh.simplices[s][i];
      forced = mesh.keys[v].is_node() && (mesh.values[v] == ctx.alpha || mesh.values[v] == ctx.beta);
    }
    if (forced) {
      ++n.zero_forced;
      continue;
    }
    ++c.failures;
    if (c.failures == 1) {
      c.worst = "zero-volume simplex " + std::to_string(s) + " not forced by the data";
      c.worst_simplex = static_cast<std::int64_t>(s);
      c.worst_cell = s < mesh.simplex_cell.size() ? static_cast<std::int64_t>(mesh.simplex_cell[s]) : -1;
      c.worst_value = 0;
    }
  }
  c.checked = mesh.simplices.size();
  c.passed = c.failures == 0;
  std::ostringstream d;
  d << mesh.simplices.size() << " simplices: " << n.positive << " positive, " << n.inverted
    << " inverted, " << n.zero << " zero-volume (" << n.zero_forced << " forced by the data)";
  c.detail = d.str();
  if (counts_out) *counts_out = n;
  return c;
}

}  // namespace tviv
