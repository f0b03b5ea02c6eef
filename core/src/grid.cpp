#include "tviv/core/grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tviv/core/error.hpp"

namespace tviv {

namespace {
template <class... Fs>
struct overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
overloaded(Fs...) -> overloaded<Fs...>;

std::int64_t structured_cells(const Index3& d) {
  if (d[0] < 2 || d[1] < 2 || d[2] < 2) return 0;
  return (d[0] - 1) * (d[1] - 1) * (d[2] - 1);
}

void structured_cell_nodes(const Index3& d, std::int64_t cell, std::span<std::int64_t> out) {
  const std::int64_t cx = d[0] - 1, cy = d[1] - 1;
  const std::int64_t i = cell % cx, j = (cell / cx) % cy, k = cell / (cx * cy);
  for (int v = 0; v < 8; ++v)
    out[v] = structured_node(d, i + (v & 1), j + ((v >> 1) & 1), k + ((v >> 2) & 1));
}
}  // namespace

GridKind grid_kind(const Grid& grid) { return static_cast<GridKind>(grid.index()); }

std::string grid_kind_name(GridKind kind) {
  switch (kind) {
    case GridKind::Regular: return "regular";
    case GridKind::Curvilinear: return "curvilinear";
    case GridKind::Tetrahedral: return "tetrahedral";
  }
  return "unknown";
}

CellKind cell_kind(const Grid& grid) {
  return std::holds_alternative<TetrahedralGrid>(grid) ? CellKind::Tetrahedron
                                                       : CellKind::Hexahedron;
}

int cell_vertex_count(CellKind kind) { return kind == CellKind::Hexahedron ? 8 : 4; }

std::int64_t node_count(const Grid& grid) {
  return std::visit(overloaded{
                        [](const RegularGrid& g) { return g.dims[0] * g.dims[1] * g.dims[2]; },
                        [](const CurvilinearGrid& g) { return g.dims[0] * g.dims[1] * g.dims[2]; },
                        [](const TetrahedralGrid& g) {
                          return static_cast<std::int64_t>(g.points.size());
                        }},
                    grid);
}

std::int64_t cell_count(const Grid& grid) {
  return std::visit(overloaded{[](const RegularGrid& g) { return structured_cells(g.dims); },
                               [](const CurvilinearGrid& g) { return structured_cells(g.dims); },
                               [](const TetrahedralGrid& g) {
                                 return static_cast<std::int64_t>(g.tets.size());
                               }},
                    grid);
}

Vec3 node_position(const Grid& grid, std::int64_t node) {
  return std::visit(overloaded{[node](const RegularGrid& g) {
                                 const std::int64_t i = node % g.dims[0];
                                 const std::int64_t j = (node / g.dims[0]) % g.dims[1];
                                 const std::int64_t k = node / (g.dims[0] * g.dims[1]);
                                 return Vec3{g.origin[0] + g.spacing[0] * double(i),
                                             g.origin[1] + g.spacing[1] * double(j),
                                             g.origin[2] + g.spacing[2] * double(k)};
                               },
                               [node](const CurvilinearGrid& g) { return g.points[node]; },
                               [node](const TetrahedralGrid& g) { return g.points[node]; }},
                    grid);
}

Vec3 position_origin(const Grid& grid) {
  if (const auto* g = std::get_if<RegularGrid>(&grid)) return g->origin;
  Vec3 origin{0, 0, 0};
  if (node_count(grid) == 0) return origin;
  const auto box = grid_bounds(grid);
  for (int a = 0; a < 3; ++a) {
    const double lo = box[0][a], hi = box[1][a];
    if (lo > 0 && hi <= 2 * lo) origin[a] = lo;
    else if (hi < 0 && lo >= 2 * hi) origin[a] = hi;
  }
  return origin;
}

Vec3 relative_node_position(const Grid& grid, std::int64_t node, const Vec3& origin) {
  if (const auto* g = std::get_if<RegularGrid>(&grid); g && origin == g->origin) {
    const std::int64_t i = node % g->dims[0];
    const std::int64_t j = (node / g->dims[0]) % g->dims[1];
    const std::int64_t k = node / (g->dims[0] * g->dims[1]);
    return Vec3{g->spacing[0] * double(i), g->spacing[1] * double(j), g->spacing[2] * double(k)};
  }
  const Vec3 p = node_position(grid, node);
  return Vec3{p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]};
}

std::array<Vec3, 2> relative_grid_bounds(const Grid& grid, const Vec3& origin) {
  if (const auto* g = std::get_if<RegularGrid>(&grid); g && origin == g->origin && node_count(grid) > 0)
    return {relative_node_position(grid, 0, origin), relative_node_position(grid, node_count(grid) - 1, origin)};
  auto b = grid_bounds(grid);
  for (auto& corner : b)
    for (int a = 0; a < 3; ++a) corner[a] -= origin[a];
  return b;
}

void cell_nodes(const Grid& grid, std::int64_t cell, std::span<std::int64_t> out) {
  std::visit(overloaded{[&](const RegularGrid& g) { structured_cell_nodes(g.dims, cell, out); },
                        [&](const CurvilinearGrid& g) { structured_cell_nodes(g.dims, cell, out); },
                        [&](const TetrahedralGrid& g) {
                          std::copy(g.tets[cell].begin(), g.tets[cell].end(), out.begin());
                        }},
             grid);
}

std::array<Vec3, 2> grid_bounds(const Grid& grid) {
  const double inf = std::numeric_limits<double>::infinity();
  std::array<Vec3, 2> b{Vec3{inf, inf, inf}, Vec3{-inf, -inf, -inf}};
  auto extend = [&b](const Vec3& p) {
    for (int a = 0; a < 3; ++a) {
      b[0][a] = std::min(b[0][a], p[a]);
      b[1][a] = std::max(b[1][a], p[a]);
    }
  };
  if (const auto* g = std::get_if<RegularGrid>(&grid)) {
    if (node_count(grid) == 0) return b;
    extend(g->origin);
    Vec3 far;
    for (int a = 0; a < 3; ++a) far[a] = g->origin[a] + g->spacing[a] * double(g->dims[a] - 1);
    extend(far);
    return b;
  }
  const auto& pts = std::holds_alternative<CurvilinearGrid>(grid)
                        ? std::get<CurvilinearGrid>(grid).points
                        : std::get<TetrahedralGrid>(grid).points;
  for (const Vec3& p : pts) extend(p);
  return b;
}

Index3 grid_dims(const Grid& grid) {
  if (const auto* g = std::get_if<RegularGrid>(&grid)) return g->dims;
  if (const auto* g = std::get_if<CurvilinearGrid>(&grid)) return g->dims;
  return Index3{node_count(grid), 1, 1};
}

std::int64_t checked_node_count(const Index3& dims, const std::string& source,
                                std::int64_t limit) {
  std::int64_t n = 1;
  for (std::int64_t d : dims) {
    if (d <= 0)
      throw InputError(source, "dimensions",
                       "each dimension must be positive, got " + std::to_string(d));
    if (n > limit / d)
      throw InputError(source, "dimensions",
                       "product of dimensions " + std::to_string(dims[0]) + " x " +
                           std::to_string(dims[1]) + " x " + std::to_string(dims[2]) +
                           " overflows or exceeds " + std::to_string(limit) + " nodes");
    n *= d;
  }
  return n;
}

void check_grid(const Grid& grid, const std::string& source) {
  if (const auto* g = std::get_if<RegularGrid>(&grid)) {
    checked_node_count(g->dims, source);
    for (double s : g->spacing)
      if (!(s > 0) || !std::isfinite(s))
        throw InputError(source, "spacing", "spacing must be positive and finite");
  } else if (const auto* g = std::get_if<CurvilinearGrid>(&grid)) {
    const std::int64_t n = checked_node_count(g->dims, source);
    if (static_cast<std::int64_t>(g->points.size()) != n)
      throw InputError(source, "points",
                       "expected " + std::to_string(n) + " points for the dimensions, got " +
                           std::to_string(g->points.size()));
  } else {
    const auto& t = std::get<TetrahedralGrid>(grid);
    const auto n = static_cast<std::int64_t>(t.points.size());
    for (std::size_t c = 0; c < t.tets.size(); ++c)
      for (std::int64_t v : t.tets[c])
        if (v < 0 || v >= n)
          throw InputError(source, "cell " + std::to_string(c),
                           "point index " + std::to_string(v) + " out of range [0, " +
                               std::to_string(n) + ")");
  }
  for (std::int64_t node = 0; !std::holds_alternative<RegularGrid>(grid) && node < node_count(grid);
       ++node) {
    const Vec3 p = node_position(grid, node);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InputError(source, "point " + std::to_string(node), "coordinate is NaN or infinite");
  }
}

}  // namespace tviv
