#include "tviv/render/draw_list.hpp"

#include <algorithm>
#include <limits>

namespace tviv::render {

std::array<double, 3> ColorMap::at(double t) const {
  if (colours.empty()) return {1, 1, 1};
  auto col = [&](std::size_t i) {
    return std::array<double, 3>{colours[i][0], colours[i][1], colours[i][2]};
  };
  if (times.size() < 2 || t <= times.front()) return col(0);
  if (t >= times.back()) return col(times.size() - 1);
  std::size_t i = std::size_t(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
  const double u = (t - times[i]) / (times[i + 1] - times[i]);
  std::array<double, 3> c;
  for (int k = 0; k < 3; ++k) c[k] = (1 - u) * colours[i][k] + u * colours[i + 1][k];
  return c;
}

ColorMap ColorMap::constant(std::array<float, 3> colour) { return ColorMap{{0.0}, {colour}}; }

ColorMap ColorMap::paper(const std::vector<double>& step_times) {
  ColorMap map;
  map.times = step_times;
  if (step_times.size() <= 2) {
    map.colours = {{0, 1, 0}, {1, 0, 0}};
    if (step_times.size() < 2) map.colours.resize(step_times.size());
  } else if (step_times.size() == 3) {
    map.colours = {{0, 0, 1}, {0, 1, 0}, {1, 0, 0}};
  } else {  // more steps: blue -> green -> red spread evenly
    const std::size_t n = step_times.size();
    for (std::size_t i = 0; i < n; ++i) {
      const float u = float(i) / float(n - 1);
      if (u <= 0.5f) map.colours.push_back({0, 2 * u, 1 - 2 * u});
      else map.colours.push_back({2 * u - 1, 2 - 2 * u, 0});
    }
  }
  // Each interior step's colour is a hat over two step intervals, an end step's over one: doubling
  // the end colours gives every step the same weight over a region that persists through all
  // steps, so that it composites to white (blue + green + red), as in the paper's Figure 13.
  if (map.colours.size() >= 3) {
    for (float& c : map.colours.front()) c *= 2;
    for (float& c : map.colours.back()) c *= 2;
  }
  return map;
}

const char* to_string(PtVariant v) {
  switch (v) {
    case PtVariant::exact: return "exact";
    case PtVariant::cheap: return "cheap";
    case PtVariant::plain: return "plain";
    case PtVariant::ray: return "ray";
  }
  return "?";
}

const char* to_string(Compositing c) {
  return c == Compositing::additive ? "additive" : "maximum";
}

const char* to_string(PtClassification c) {
  switch (c) {
    case PtClassification::cpu: return "cpu";
    case PtClassification::geometry_shader: return "geometry_shader";
    case PtClassification::cpu_covering: return "cpu_covering";
  }
  return "?";
}

ThickTetMesh unit_thickness(const TetMesh3& mesh) {
  ThickTetMesh out;
  out.origin = mesh.origin;
  out.points = mesh.points;
  out.t = mesh.t.size() == mesh.points.size() ? mesh.t : std::vector<double>(mesh.points.size(), 0.0);
  out.dt.assign(mesh.points.size(), 1.0);
  out.tets = mesh.tets;
  out.tet_class.assign(mesh.tets.size(), 0);
  out.tet_source.resize(mesh.tets.size());
  for (std::size_t i = 0; i < mesh.tets.size(); ++i) out.tet_source[i] = std::uint32_t(i);
  return out;
}

void bounds(const DrawList& list, std::array<double, 3>& lo, std::array<double, 3>& hi) {
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  auto add = [&](const std::array<double, 3>& p) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  };
  for (const auto& v : list.volumes)
    for (const auto& tet : v.mesh->tets)
      for (auto i : tet) add(world_position(v.mesh->origin, v.mesh->points[i]));
  for (const auto& s : list.surfaces)
    for (const auto& tri : s.mesh->triangles)
      for (auto i : tri) add(world_position(s.mesh->origin, s.mesh->points[i]));
  if (lo[0] > hi[0]) {
    lo = {0, 0, 0};
    hi = {1, 1, 1};
  }
}

}  // namespace tviv::render
