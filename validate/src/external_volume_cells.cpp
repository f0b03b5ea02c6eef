// Point location on curvilinear and tetrahedral data grids (external_volume_cells.hpp).
#include "external_volume_cells.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>

#include "tviv/validate/external_volume.hpp"

namespace tviv::detail {

namespace {

constexpr double kUnitRoundoff = 0x1p-53;

// Corner pairs joined by a cell edge: hexahedron corners differing in one offset bit; every
// pair of a tetrahedron.
std::vector<std::pair<int, int>> cell_edges(int corners) {
  std::vector<std::pair<int, int>> e;
  if (corners == 4) {
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) e.emplace_back(i, j);
  } else {
    for (int v = 0; v < 8; ++v)
      for (int bit = 1; bit < 8; bit <<= 1)
        if (!(v & bit)) e.emplace_back(v, v | bit);
  }
  return e;
}

// A hexahedron's face diagonals: corners differing in exactly two offset bits.
std::vector<std::pair<int, int>> face_diagonals() {
  std::vector<std::pair<int, int>> e;
  for (int v = 0; v < 8; ++v)
    for (int w = v + 1; w < 8; ++w)
      if (std::popcount(static_cast<unsigned>(v ^ w)) == 2) e.emplace_back(v, w);
  return e;
}

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double det3(const Vec3& a, const Vec3& b, const Vec3& c) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
}

// Trilinear weights of the 8 corners (vertex i has offset bit j along axis j) at (u, v, w).
std::array<double, 8> trilinear_weights(const Vec3& u) {
  std::array<double, 8> w;
  for (int i = 0; i < 8; ++i) {
    w[i] = 1;
    for (int c = 0; c < 3; ++c) w[i] *= (i >> c & 1) ? u[c] : 1.0 - u[c];
  }
  return w;
}

}  // namespace

double CellLocator::snap_bound(double a, double b) const {
  return kPositionUlps * roundoff_ * (std::abs(a) + std::abs(b)) + 4 * kUnitRoundoff * (std::abs(a) + std::abs(b));
}

namespace {
double norm_inf(const Vec3& x) { return std::max({std::abs(x[0]), std::abs(x[1]), std::abs(x[2])}); }
double norm2(const Vec3& x) { return std::sqrt(dot(x, x)); }
}  // namespace

double CellLocator::rounding_distance(double scale) const {
  return std::sqrt(3.0) * snap_bound(scale, 0.0);
}

CellLocator::CellLocator(const Grid& grid, std::span<const double> values, double roundoff)
    : f_(values), roundoff_(roundoff), corners_(cell_vertex_count(cell_kind(grid))) {
  const std::int64_t nodes = node_count(grid), cells = cell_count(grid);
  pos_.resize(static_cast<std::size_t>(nodes));
  for (std::int64_t n = 0; n < nodes; ++n) pos_[static_cast<std::size_t>(n)] = node_position(grid, n);
  cell_nodes_.resize(static_cast<std::size_t>(cells * corners_));
  cell_box_.resize(static_cast<std::size_t>(cells));
  for (std::int64_t c = 0; c < cells; ++c) {
    cell_nodes(grid, c, std::span(cell_nodes_.data() + c * corners_, static_cast<std::size_t>(corners_)));
    auto& box = cell_box_[static_cast<std::size_t>(c)];
    box = {pos_[static_cast<std::size_t>(nodes_of(c)[0])], pos_[static_cast<std::size_t>(nodes_of(c)[0])]};
    for (int i = 1; i < corners_; ++i)
      for (int a = 0; a < 3; ++a) {
        const double x = pos_[static_cast<std::size_t>(nodes_of(c)[i])][a];
        box[0][a] = std::min(box[0][a], x);
        box[1][a] = std::max(box[1][a], x);
      }
  }
  bounds_ = grid_bounds(grid);
  const auto per_axis = static_cast<std::int64_t>(std::max(1.0, std::ceil(std::cbrt(static_cast<double>(cells)))));
  bins_ = {per_axis, per_axis, per_axis};
  bin_cells_.resize(static_cast<std::size_t>(per_axis * per_axis * per_axis));
  for (std::int64_t c = 0; c < cells; ++c) {
    Index3 lo, hi;
    for (int a = 0; a < 3; ++a) {
      const double extent = bounds_[1][a] - bounds_[0][a];
      auto bin = [&](double x) {
        const double u = extent > 0 ? (x - bounds_[0][a]) / extent * static_cast<double>(bins_[a]) : 0.0;
        return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(u)), 0, bins_[a] - 1);
      };
      lo[a] = bin(cell_box_[static_cast<std::size_t>(c)][0][a]);
      hi[a] = bin(cell_box_[static_cast<std::size_t>(c)][1][a]);
    }
    for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
        for (std::int64_t i = lo[0]; i <= hi[0]; ++i)
          bin_cells_[static_cast<std::size_t>(i + bins_[0] * (j + bins_[1] * k))].push_back(
              static_cast<std::uint32_t>(c));
  }
  // Boundary faces: a tetrahedral grid's triangles used by one tetrahedron; a structured grid's
  // quadrilaterals on its six sides.
  if (const auto* tets = std::get_if<TetrahedralGrid>(&grid)) {
    std::map<std::array<std::int64_t, 3>, int> uses;
    for (const auto& t : tets->tets)
      for (int skip = 0; skip < 4; ++skip) {
        std::array<std::int64_t, 3> f;
        for (int i = 0, n = 0; i < 4; ++i)
          if (i != skip) f[static_cast<std::size_t>(n++)] = t[static_cast<std::size_t>(i)];
        std::sort(f.begin(), f.end());
        ++uses[f];
      }
    for (const auto& [f, n] : uses)
      if (n == 1) faces_.push_back({f[0], f[1], f[2], -1});
  } else {
    const Index3 d = grid_dims(grid);
    for (int axis = 0; axis < 3; ++axis) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (std::int64_t side : {std::int64_t{0}, d[axis] - 1})
        for (std::int64_t a = 0; a + 1 < d[u]; ++a)
          for (std::int64_t b = 0; b + 1 < d[v]; ++b) {
            std::array<std::int64_t, 4> f;
            for (int corner = 0; corner < 4; ++corner) {
              Index3 ijk;
              ijk[axis] = side;
              ijk[u] = a + (corner & 1);
              ijk[v] = b + (corner >> 1);
              f[static_cast<std::size_t>(corner)] = structured_node(d, ijk[0], ijk[1], ijk[2]);
            }
            std::sort(f.begin(), f.end());
            faces_.push_back(f);
          }
    }
  }
  for (std::size_t i = 0; i < faces_.size(); ++i)
    for (std::int64_t n : faces_[i])
      if (n >= 0) node_faces_[n].push_back(static_cast<std::uint32_t>(i));
}

std::size_t CellLocator::bin_of(const Vec3& p) const {
  Index3 b;
  for (int a = 0; a < 3; ++a) {
    const double extent = bounds_[1][a] - bounds_[0][a];
    const double u = extent > 0 ? (p[a] - bounds_[0][a]) / extent * static_cast<double>(bins_[a]) : 0.0;
    b[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(u)), 0, bins_[a] - 1);
  }
  return static_cast<std::size_t>(b[0] + bins_[0] * (b[1] + bins_[1] * b[2]));
}

std::optional<GridSite> CellLocator::locate(const Vec3& p) const {
  const std::vector<std::uint32_t>& candidates = bin_cells_[bin_of(p)];
  static const std::vector<std::pair<int, int>> hex_edges = cell_edges(8), tet_edges = cell_edges(4),
                                                hex_diagonals = face_diagonals(), none;
  const auto& edges = corners_ == 8 ? hex_edges : tet_edges;
  const auto& diagonals = corners_ == 8 ? hex_diagonals : none;
  auto near_box = [&](std::uint32_t c) {
    const auto& box = cell_box_[c];
    for (int a = 0; a < 3; ++a) {
      const double slack = snap_bound(box[0][a], box[1][a]);
      if (p[a] < box[0][a] - slack || p[a] > box[1][a] + slack) return false;
    }
    return true;
  };
  // A node or an edge of any candidate cell first: the cell they are found in does not matter.
  for (std::uint32_t c : candidates) {
    if (!near_box(c)) continue;
    const std::int64_t* n = nodes_of(c);
    for (int i = 0; i < corners_; ++i) {
      const Vec3& x = pos_[static_cast<std::size_t>(n[i])];
      if (norm2(sub(p, x)) <= rounding_distance(2 * norm_inf(x)))
        return GridSite{GridSite::Kind::Node, n[i], -1, 0.0, c, {}};
    }
    for (const auto& [i, j] : edges) {
      const std::int64_t a = std::min(n[i], n[j]), b = std::max(n[i], n[j]);
      const Vec3 &pa = pos_[static_cast<std::size_t>(a)], &pb = pos_[static_cast<std::size_t>(b)];
      const Vec3 d = sub(pb, pa);
      const double dd = dot(d, d);
      if (!(dd > 0)) continue;
      const double s = std::clamp(dot(sub(p, pa), d) / dd, 0.0, 1.0);
      const Vec3 q{pa[0] + s * d[0], pa[1] + s * d[1], pa[2] + s * d[2]};
      if (norm2(sub(p, q)) <= rounding_distance(norm_inf(pa) + norm_inf(pb)))
        return GridSite{GridSite::Kind::Edge, a, b, s, c, {}};
    }
  }
  // Then a face diagonal of any candidate (where a clip of already-cut or tetrahedralised cells
  // puts its crossings: VTK's second clip, on the first one's wedges and pyramids).
  for (std::uint32_t c : candidates) {
    if (!near_box(c)) continue;
    const std::int64_t* n = nodes_of(c);
    for (const auto& [i, j] : diagonals) {
      const std::int64_t a = std::min(n[i], n[j]), b = std::max(n[i], n[j]);
      const Vec3 &pa = pos_[static_cast<std::size_t>(a)], &pb = pos_[static_cast<std::size_t>(b)];
      const Vec3 d = sub(pb, pa);
      const double dd = dot(d, d);
      if (!(dd > 0)) continue;
      const double s = std::clamp(dot(sub(p, pa), d) / dd, 0.0, 1.0);
      const Vec3 q{pa[0] + s * d[0], pa[1] + s * d[1], pa[2] + s * d[2]};
      if (norm2(sub(p, q)) <= rounding_distance(norm_inf(pa) + norm_inf(pb)))
        return GridSite{GridSite::Kind::Diagonal, a, b, s, c, {}};
    }
  }
  // Inside: the candidate the point is least outside of.
  std::optional<GridSite> best;
  double best_outside = INFINITY, best_slack = 0;
  for (std::uint32_t c : candidates) {
    if (!near_box(c)) continue;
    const std::int64_t* n = nodes_of(c);
    GridSite site{GridSite::Kind::Cell, -1, -1, 0.0, c, {}};
    double outside = 0;
    if (corners_ == 4) {
      const Vec3& x0 = pos_[static_cast<std::size_t>(n[0])];
      const Vec3 e1 = sub(pos_[static_cast<std::size_t>(n[1])], x0),
                 e2 = sub(pos_[static_cast<std::size_t>(n[2])], x0),
                 e3 = sub(pos_[static_cast<std::size_t>(n[3])], x0), q = sub(p, x0);
      const double det = det3(e1, e2, e3);
      if (det == 0) continue;
      site.w[1] = det3(q, e2, e3) / det;
      site.w[2] = det3(e1, q, e3) / det;
      site.w[3] = det3(e1, e2, q) / det;
      site.w[0] = 1.0 - site.w[1] - site.w[2] - site.w[3];
      for (int i = 0; i < 4; ++i) outside = std::max(outside, -site.w[static_cast<std::size_t>(i)]);
    } else {
      // Newton on x(u) = sum_i w_i(u) x_i from the cell's centre.
      Vec3 u{0.5, 0.5, 0.5};
      for (int iter = 0; iter < 30; ++iter) {
        const auto w = trilinear_weights(u);
        Vec3 x{0, 0, 0};
        double J[3][3] = {};
        for (int i = 0; i < 8; ++i) {
          const Vec3& xi = pos_[static_cast<std::size_t>(n[i])];
          for (int a = 0; a < 3; ++a) x[a] += w[static_cast<std::size_t>(i)] * xi[a];
          for (int c2 = 0; c2 < 3; ++c2) {
            // d w_i / d u_c2
            double dw = (i >> c2 & 1) ? 1.0 : -1.0;
            for (int o = 0; o < 3; ++o)
              if (o != c2) dw *= (i >> o & 1) ? u[o] : 1.0 - u[o];
            for (int a = 0; a < 3; ++a) J[a][c2] += dw * xi[a];
          }
        }
        const Vec3 r = sub(p, x);
        const Vec3 c0{J[0][0], J[1][0], J[2][0]}, c1{J[0][1], J[1][1], J[2][1]}, c2v{J[0][2], J[1][2], J[2][2]};
        const double det = det3(c0, c1, c2v);
        if (det == 0) break;
        const Vec3 du{det3(r, c1, c2v) / det, det3(c0, r, c2v) / det, det3(c0, c1, r) / det};
        for (int a = 0; a < 3; ++a) u[a] += du[a];
        if (std::max({std::abs(du[0]), std::abs(du[1]), std::abs(du[2])}) < 1e-15) break;
      }
      for (int a = 0; a < 3; ++a) {
        outside = std::max({outside, -u[a], u[a] - 1.0});
        u[a] = std::clamp(u[a], 0.0, 1.0);
      }
      site.w = trilinear_weights(u);
      if (!std::isfinite(outside)) continue;
    }
    if (outside < best_outside) {
      best_outside = outside;
      best = site;
      best_slack = kOutsideSlack + rounding_distance(2 * norm_inf(p)) / shortest_edge(c);
    }
  }
  if (!best || best_outside > best_slack) return std::nullopt;
  if (corners_ == 4)
    for (int i = 0; i < 4; ++i) best->w[static_cast<std::size_t>(i)] = std::max(best->w[static_cast<std::size_t>(i)], 0.0);
  return best;
}

std::pair<double, double> CellLocator::value(const GridSite& site, const Vec3& p) const {
  auto f = [&](std::int64_t n) { return f_[static_cast<std::size_t>(n)]; };
  // The stored point's distance from the exact one, bounded per coordinate as in locate().
  auto moved = [&](const Vec3& a, const Vec3& b) { return rounding_distance(norm_inf(a) + norm_inf(b)); };
  if (site.kind == GridSite::Kind::Node) return {f(site.a), 16.0 * kUnitRoundoff * std::abs(f(site.a))};
  if (site.kind == GridSite::Kind::Edge || site.kind == GridSite::Kind::Diagonal) {
    const double fa = f(site.a), fb = f(site.b);
    const Vec3 &pa = pos_[static_cast<std::size_t>(site.a)], &pb = pos_[static_cast<std::size_t>(site.b)];
    const double length = std::sqrt(dot(sub(pb, pa), sub(pb, pa)));
    return {fa + site.s * (fb - fa), 2.0 * std::abs(fb - fa) * moved(pa, pb) / length +
                                         16.0 * kUnitRoundoff * std::max(std::abs(fa), std::abs(fb))};
  }
  const std::int64_t* n = nodes_of(site.cell);
  double v = 0, lo = INFINITY, hi = -INFINITY, mag = 0, shortest = INFINITY;
  for (int i = 0; i < corners_; ++i) {
    const double fi = f(n[i]);
    v += site.w[static_cast<std::size_t>(i)] * fi;
    lo = std::min(lo, fi);
    hi = std::max(hi, fi);
    mag = std::max(mag, std::abs(fi));
  }
  shortest = shortest_edge(site.cell);
  return {v, 2.0 * (hi - lo) * moved(p, p) / shortest + 16.0 * kUnitRoundoff * mag};
}

double CellLocator::shortest_edge(std::int64_t cell) const {
  static const std::vector<std::pair<int, int>> hex_edges = cell_edges(8), tet_edges = cell_edges(4);
  const std::int64_t* n = nodes_of(cell);
  double shortest = INFINITY;
  for (const auto& [i, j] : corners_ == 8 ? hex_edges : tet_edges)
    shortest = std::min(shortest, norm2(sub(pos_[static_cast<std::size_t>(n[i])], pos_[static_cast<std::size_t>(n[j])])));
  return shortest;
}

Vec3 CellLocator::table_position(const GridSite& site, const Vec3& p) const {
  if (site.kind == GridSite::Kind::Node) return pos_[static_cast<std::size_t>(site.a)];
  if (site.kind == GridSite::Kind::Edge || site.kind == GridSite::Kind::Diagonal) {
    const Vec3 &a = pos_[static_cast<std::size_t>(site.a)], &b = pos_[static_cast<std::size_t>(site.b)];
    return {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
  }
  return p;
}

bool CellLocator::on_boundary(const std::array<const GridSite*, 3>& sites) const {
  std::int64_t nodes[6];
  int count = 0;
  for (const GridSite* s : sites) {
    if (s->kind == GridSite::Kind::Cell) return false;
    nodes[count++] = s->a;
    if (s->kind != GridSite::Kind::Node) nodes[count++] = s->b;
  }
  const auto it = node_faces_.find(nodes[0]);
  if (it == node_faces_.end()) return false;
  for (std::uint32_t f : it->second) {
    const auto& face = faces_[f];
    if (std::all_of(nodes, nodes + count,
                    [&](std::int64_t n) { return std::find(face.begin(), face.end(), n) != face.end(); }))
      return true;
  }
  return false;
}

}  // namespace tviv::detail
