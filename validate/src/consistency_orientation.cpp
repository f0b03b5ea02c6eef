// Exact orientation of every 4-simplex (consistency.hpp), with tviv's orientation predicates
// (tviv/geometry/orientation_predicates.hpp: a static filter, then CGAL exact).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>
#include <variant>

#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/orientation_predicates.hpp"
#include "tviv/validate/consistency.hpp"
#include "orientation_certified.hpp"

namespace tviv {

namespace {
using Point4 = std::array<double, 4>;

// +1 / -1 / 0 against the standard simplex (det(p1 - p0, ..., p4 - p0) > 0 is positive).
int orientation_sign(const std::array<Point4, 5>& p) {
  return orient4d(p[0], p[1], p[2], p[3], p[4]);
}

// The same sign for points with integer coordinates (the table positions below), in exact
// integer arithmetic: within one cell the differences are at most 2 in each coordinate, so the
// determinant is a small integer. Exact zeros are common there (the table's vertical
// simplices), and an exact zero is what a floating-point filter cannot certify: the filtered
// predicate would pay the multiprecision fallback for each. Differences beyond 2^20 (vertices
// far apart: not one cell's) go to the predicate, where 128-bit products could overflow.
int integer_orientation_sign(const std::array<Point4, 5>& p) {
  std::array<std::array<std::int64_t, 4>, 5> q;
  for (int i = 0; i < 5; ++i)
    for (int c = 0; c < 4; ++c) {
      const double d = p[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)] -
                       p[0][static_cast<std::size_t>(c)];  // exact: integers below 2^53
      if (!(std::abs(d) <= 0x1p20)) return orientation_sign(p);
      q[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)] = static_cast<std::int64_t>(d);
    }
  return detail::small_integer_orientation(q);
}

// Whether four points of R^4 are affinely dependent with rank at most 2 (on one plane): every
// 3x3 minor of their differences is zero, i.e. each of the four coordinate projections to R^3
// is flat (exact orient3d).
bool spans_at_most_a_plane(const std::array<Point4, 4>& q) {
  for (int drop = 0; drop < 4; ++drop) {
    std::array<std::array<double, 3>, 4> r;
    for (int k = 0; k < 4; ++k)
      for (int c = 0, m = 0; c < 4; ++c)
        if (c != drop) r[k][m++] = q[k][c];
    if (orient3d(r[0], r[1], r[2], r[3]) != 0) return false;
  }
  return true;
}

// Sign of a tetrahedron against the prism table's reference tet (origin, 2e0, 2e1, 2e2), which
// orient3d calls positive.
int tet_sign(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return orient3d({a[0], a[1], a[2]}, {b[0], b[1], b[2]}, {c[0], c[1], c[2]}, {d[0], d[1], d[2]});
}

// The simplex at the table's own vertex positions, in doubled integer coordinates (a node at
// twice its table coordinates, a crossing at the sum of its edge's two: the midpoint, doubled),
// so every coordinate is a small integer and the orientation is exact by construction of the
// input, not only of the predicate. Returns the sign times the frame's orientation (the grid's
// handedness, or the tetrahedron's), or nullopt when the frame is unknown (no grid, no cell, a
// vertex not on its cell).
class TableFrame {
 public:
  // `decode_every_point`: decode every point's edge ends up front (worth it when most
  // simplices are judged here; not when the certificate has judged most of them).
  TableFrame(const SimplexMesh4& mesh, const VolumeContext& ctx, bool decode_every_point)
      : mesh_(mesh), ctx_(ctx) {
    if (!ctx.grid) return;
    nodes_ = static_cast<std::uint64_t>(node_count(*ctx.grid));
    cells_ = static_cast<std::uint64_t>(cell_count(*ctx.grid));
    tetrahedral_ = std::holds_alternative<TetrahedralGrid>(*ctx.grid);
    if (!tetrahedral_) {
      dims_ = grid_dims(*ctx.grid);
      handedness_ = ctx.handedness != 0 ? ctx.handedness : grid_handedness(*ctx.grid);
      if (!decode_every_point) return;
      // Index-space coordinates of both ends of every point's edge, once per point (a point is
      // shared by many simplices; the divisions that decode a node id dominate otherwise).
      ends_.resize(mesh.points.size());
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ends_.size(), 4096), [&](const auto& r) {
        for (std::size_t v = r.begin(); v < r.end(); ++v)
          ends_[v] = {structured_point(mesh.keys[v].a), structured_point(mesh.keys[v].b)};
      });
    }
  }

  // The first vertex (0..4) whose key is not on the simplex's space-time cell (the cell's nodes
  // at its two steps), or -1; -1 too when the mesh names no cells. A table entry only uses its
  // own cell's nodes and edges, so such a simplex came from somewhere else.
  int off_cell_vertex(std::size_t s) const {
    if (!ctx_.grid || nodes_ == 0 || cells_ == 0 || s >= mesh_.simplex_cell.size()) return -1;
    const std::uint64_t st_cell = mesh_.simplex_cell[s];
    const auto cell = static_cast<std::int64_t>(st_cell % cells_);
    const std::uint64_t step = st_cell / cells_;
    if (!tetrahedral_) {  // the cell's box [i, i + 1] x [j, j + 1] x [k, k + 1] x [step, step + 1]
      const std::int64_t nx = dims_[0] - 1, ny = dims_[1] - 1;
      const Point4 lo{static_cast<double>(cell % nx), static_cast<double>(cell / nx % ny),
                      static_cast<double>(cell / (nx * ny)), static_cast<double>(step)};
      auto inside = [&](const Point4& q) {
        for (int c = 0; c < 4; ++c)
          if (!(q[c] >= lo[c] && q[c] <= lo[c] + 1)) return false;
        return true;
      };
      for (int i = 0; i < 5; ++i) {
        const auto e = ends_of(mesh_.simplices[s][i]);
        if (!inside(e[0]) || !inside(e[1])) return i;
      }
      return -1;
    }
    std::array<std::int64_t, 8> raw{};
    const std::size_t count = tetrahedral_ ? 4 : 8;
    cell_nodes(*ctx_.grid, cell, std::span<std::int64_t>(raw.data(), count));
    auto on_cell = [&](SpaceTimeNode id) {
      const auto n = static_cast<std::int64_t>(id % nodes_);
      const std::uint64_t k = id / nodes_;
      return (k == step || k == step + 1) &&
             std::find(raw.begin(), raw.begin() + static_cast<std::ptrdiff_t>(count), n) !=
                 raw.begin() + static_cast<std::ptrdiff_t>(count);
    };
    for (int i = 0; i < 5; ++i) {
      const VertexKey& key = mesh_.keys[mesh_.simplices[s][i]];
      if (!on_cell(key.a) || !on_cell(key.b)) return i;
    }
    return -1;
  }

  std::optional<int> sign(std::size_t s) const {
    std::array<Point4, 5> end_a{}, end_b{};
    int frame = 0;
    if (!table_ends(s, end_a, end_b, frame)) return std::nullopt;
    std::array<Point4, 5> p{};
    for (int i = 0; i < 5; ++i)
      for (int c = 0; c < 4; ++c) p[i][c] = end_a[i][c] + end_b[i][c];
    // Zero here is a "vertical" simplex of the table (table_generation.hpp): one the table
    // orients by its lifted isosurface, not by these positions (vertical_sign).
    return frame * integer_orientation_sign(p);
  }

  // A simplex flat at the table's positions because it holds the alpha and the beta crossing of
  // one edge (both at the edge's midpoint there), judged at the table's positions moved an
  // infinitesimal step eps towards the interpolated ones: a crossing at edge parameter u sits at
  // mid + eps (u - 1/2) (b - a). The determinant then vanishes at eps = 0 because each such pair
  // (i < j) coincides; subtracting row i from row j leaves eps (u_j - u_i) (b - a), so the
  // lowest-order term in eps is the determinant with point j's row replaced by the direction
  // sign(u_j - u_i) (b - a), one factor eps per pair. That is the lifted isosurface's
  // orientation the table generator gives these simplices: the beta crossing lies beyond the
  // alpha crossing towards the edge's larger value, as it does at the interpolated positions.
  // sign(u_j - u_i) is read from the real points (`real`), which extraction places by
  // a + u (b - a) per coordinate, monotone in u: any coordinate in which the two differ gives it,
  // against the real edge's direction there (`edge_end`: real position of a space-time node).
  // nullopt when the first order vanishes too, or the pair coincides at its real points (then
  // the real volume is zero, which the zero-volume rules judge).
  template <class EdgeEnd>
  std::optional<int> vertical_sign(std::size_t s, const std::array<Point4, 5>& real,
                                   EdgeEnd&& edge_end) const {
    std::array<Point4, 5> end_a{}, end_b{};
    int frame = 0;
    if (!table_ends(s, end_a, end_b, frame)) return std::nullopt;
    std::array<Point4, 5> p{};
    for (int i = 0; i < 5; ++i)
      for (int c = 0; c < 4; ++c) p[i][c] = end_a[i][c] + end_b[i][c];
    int pairs = 0;
    for (int j = 1; j < 5; ++j)
      for (int i = 0; i < j; ++i) {
        if (p[i] != p[j] || end_a[i] == end_b[i]) continue;  // not two crossings of one edge
        const VertexKey& ki = mesh_.keys[mesh_.simplices[s][i]];
        const VertexKey& kj = mesh_.keys[mesh_.simplices[s][j]];
        if (ki.a != kj.a || ki.b != kj.b) continue;
        const Point4 xa = edge_end(ki.a), xb = edge_end(ki.b);
        int order = 0;  // sign(u_j - u_i)
        for (int c = 0; c < 4 && order == 0; ++c)
          if (real[j][c] != real[i][c] && xa[c] != xb[c])
            order = ((real[j][c] > real[i][c]) == (xb[c] > xa[c])) ? 1 : -1;
        if (order == 0) return std::nullopt;
        // Point j := point i + order (b - a), in the doubled table coordinates (row j - p0 of
        // the determinant becomes the direction when i = 0; otherwise the same after the
        // integer routine subtracts p0, since p_i - p0 + d - (p_i - p0) = d).
        for (int c = 0; c < 4; ++c) p[j][c] = p[i][c] + order * (end_b[i][c] - end_a[i][c]);
        ++pairs;
      }
    if (pairs == 0) return std::nullopt;
    const int first_order = frame * integer_orientation_sign(p);
    if (first_order == 0) return std::nullopt;
    return first_order;
  }

  // True when the simplex's cell is a flat tetrahedron: every simplex of it is flat.
  bool flat_cell(std::size_t s) const {
    if (!tetrahedral_ || s >= mesh_.simplex_cell.size()) return false;
    std::array<std::int64_t, 4> raw{};
    cell_nodes(*ctx_.grid, static_cast<std::int64_t>(mesh_.simplex_cell[s] % cells_), raw);
    const Grid& g = *ctx_.grid;
    return tet_sign(node_position(g, raw[0]), node_position(g, raw[1]), node_position(g, raw[2]),
                    node_position(g, raw[3])) == 0;
  }

 private:
  // Table coordinates of both ends of every vertex's edge (a node: both ends the node), and
  // the frame's orientation (the grid's handedness, or the tetrahedron's); false when unknown.
  bool table_ends(std::size_t s, std::array<Point4, 5>& end_a, std::array<Point4, 5>& end_b,
                  int& frame) const {
    if (!ctx_.grid || nodes_ == 0) return false;
    frame = handedness_;
    if (!tetrahedral_) {
      for (int i = 0; i < 5; ++i) {
        const auto e = ends_of(mesh_.simplices[s][i]);
        end_a[i] = e[0];
        end_b[i] = e[1];
      }
      return true;
    }
    if (s >= mesh_.simplex_cell.size()) return false;
    const std::uint64_t st_cell = mesh_.simplex_cell[s];
    const std::int64_t cell = static_cast<std::int64_t>(st_cell % cells_);
    const std::uint64_t step = st_cell / cells_;
    std::array<std::int64_t, 4> raw{};
    cell_nodes(*ctx_.grid, cell, raw);
    const auto local = prism_local_order(raw);
    for (int i = 0; i < 5; ++i) {
      const VertexKey& key = mesh_.keys[mesh_.simplices[s][i]];
      const auto a = prism_point(key.a, local, step), b = prism_point(key.b, local, step);
      if (!a || !b) return false;
      end_a[i] = *a;
      end_b[i] = *b;
    }
    const Grid& g = *ctx_.grid;
    frame = tet_sign(node_position(g, local[0]), node_position(g, local[1]),
                     node_position(g, local[2]), node_position(g, local[3]));
    return true;
  }

  // Structured grids: both ends of point v's edge in index space.
  std::array<Point4, 2> ends_of(std::uint32_t v) const {
    if (!ends_.empty()) return ends_[v];
    return {structured_point(mesh_.keys[v].a), structured_point(mesh_.keys[v].b)};
  }

  // Index-space coordinates (i, j, k, step) of a space-time node.
  Point4 structured_point(SpaceTimeNode id) const {
    const auto n = static_cast<std::int64_t>(id % nodes_);
    return Point4{static_cast<double>(n % dims_[0]), static_cast<double>(n / dims_[0] % dims_[1]),
                  static_cast<double>(n / (dims_[0] * dims_[1])), static_cast<double>(id / nodes_)};
  }

  // Table coordinates (the prism's vertex v + 4 * layer at (e_{v-1}, layer)) of a space-time node.
  std::optional<Point4> prism_point(SpaceTimeNode id, const std::array<std::int64_t, 4>& local,
                                    std::uint64_t step) const {
    const auto n = static_cast<std::int64_t>(id % nodes_);
    const std::uint64_t k = id / nodes_;
    if (k != step && k != step + 1) return std::nullopt;
    const auto v = std::find(local.begin(), local.end(), n) - local.begin();
    if (v == 4) return std::nullopt;
    Point4 p{};
    if (v > 0) p[static_cast<std::size_t>(v - 1)] = 1.0;
    p[3] = static_cast<double>(k - step);
    return p;
  }

  const SimplexMesh4& mesh_;
  const VolumeContext& ctx_;
  std::uint64_t nodes_ = 0, cells_ = 0;
  bool tetrahedral_ = false;
  Index3 dims_{1, 1, 1};
  int handedness_ = 1;
  std::vector<std::array<Point4, 2>> ends_;  // structured grids: per point, its edge's two ends
};
}  // namespace

std::string orientation_detail(std::uint64_t simplices, const VolumeCounts& n) {
  std::ostringstream d;
  d << simplices << " simplices: " << n.positive << " positive, " << n.inverted << " inverted, "
    << n.zero << " zero-volume (" << n.zero_forced << " forced by the data), " << n.wrong
    << " wrongly oriented at the table's vertex positions, " << n.vertical
    << " flat there (" << n.vertical_undecided
    << " of them decided at their real points, the rest a step towards them)";
  return d.str();
}

ConsistencyCheck check_simplex_orientations(const SimplexMesh4& mesh, const VolumeContext& ctx,
                                            VolumeCounts* counts_out) {
  return detail::check_simplex_orientations_certified(mesh, ctx, counts_out, {}, {});
}

ConsistencyCheck detail::check_simplex_orientations_certified(const SimplexMesh4& mesh,
                                                              const VolumeContext& ctx,
                                                              VolumeCounts* counts_out,
                                                              std::span<const std::int8_t> table_sign,
                                                              std::span<double> volumes) {
  if (!table_sign.empty() && table_sign.size() != mesh.simplices.size())
    throw std::logic_error("check_simplex_orientations: one certified sign per simplex");
  if (!volumes.empty() && volumes.size() != mesh.simplices.size())
    throw std::logic_error("check_simplex_orientations: one volume per simplex");
  ConsistencyCheck c;
  c.name = "orientations";
  c.worst_kind = "simplex";
  VolumeCounts n;
  const TableFrame frame(mesh, ctx, table_sign.empty());
  const std::int64_t nodes = ctx.grid ? node_count(*ctx.grid) : 0;
  auto node_point = [&](SpaceTimeNode id) {
    const Vec3 x = relative_node_position(
        *ctx.grid, static_cast<std::int64_t>(id % static_cast<SpaceTimeNode>(nodes)), mesh.origin);
    return Point4{x[0], x[1], x[2],
                  ctx.times.at(static_cast<std::size_t>(id / static_cast<SpaceTimeNode>(nodes)))};
  };
  // Zero at the real points: forced by the data only when two points coincide, a crossing
  // sits on a grid node (a value equal to an isovalue puts it at parameter 0 or 1), four
  // vertices on one level set span only a plane, or the tetrahedral cell itself is flat.
  auto forced_zero = [&](std::size_t s, const std::array<Point4, 5>& p) {
    bool forced = frame.flat_cell(s);
    for (int i = 0; i < 5 && !forced; ++i)
      for (int j = i + 1; j < 5 && !forced; ++j) forced = p[i] == p[j];
    for (int i = 0; i < 5 && !forced && ctx.grid; ++i) {
      const VertexKey& key = mesh.keys[mesh.simplices[s][i]];
      if (key.is_node()) continue;
      // At parameter 0 or 1 as extraction computes it (a + s (b - a), per coordinate): at
      // s = 1 that can differ from b by a rounding, so compare with the formula, not with b.
      const Point4 a = node_point(key.a), b = node_point(key.b);
      Point4 at1;
      for (int c = 0; c < 4; ++c) at1[c] = a[c] == b[c] ? a[c] : a[c] + 1.0 * (b[c] - a[c]);
      forced = p[i] == a || p[i] == b || p[i] == at1;
    }
    // Four vertices on one isovalue's level set (their values say so: crossings of that level,
    // or nodes whose value is the isovalue) that span at most a plane, decided exactly: then
    // every simplex holding them is flat, wherever its fifth vertex is, and the zero comes from
    // where the data puts its level set (plateaus and integer data make flat pieces of it), not
    // from the fifth vertex.
    // Otherwise, four on one level set in general position excuse the zero only when the fifth
    // vertex is on a level set too (a crossing, or a node at an isovalue): integer data puts
    // all five crossings of a simplex in one hyperplane at dyadic edge parameters (the
    // isovalue-ties fixture of consistency_orientation_rules_test.cpp). That is still no proof:
    // proving it needs the edges' node values, which VolumeContext does not carry. A fifth
    // vertex that is a node with a value strictly between the isovalues, lying in the
    // hyperplane of four level-set points, is no longer excused.
    if (!forced && !mesh.values.empty()) {
      int at_alpha = 0, at_beta = 0, on_a_level = 0;
      for (int i = 0; i < 5; ++i) {
        const double f = mesh.values[mesh.simplices[s][i]];
        at_alpha += f == ctx.alpha;
        at_beta += f == ctx.beta;
        on_a_level += f == ctx.alpha || f == ctx.beta;
      }
      for (int skip = 0; skip < 5 && !forced; ++skip)
        for (const double level : {ctx.alpha, ctx.beta}) {
          std::array<Point4, 4> q;
          int n = 0;
          for (int i = 0; i < 5; ++i)
            if (i != skip && mesh.values[mesh.simplices[s][i]] == level) q[n++] = p[i];
          if (n == 4 && spans_at_most_a_plane(q)) {
            forced = true;
            break;
          }
        }
      forced = forced || ((at_alpha >= 4 || at_beta >= 4) && on_a_level == 5);
    }
    return forced;
  };

  // The predicates per simplex in parallel (each simplex's verdict is its own), then the counts,
  // the total and the worst offender in simplex order, so the report ignores the thread count.
  enum Verdict : std::uint8_t {
    positive, inverted, wrong, zero_forced, zero_unforced, no_frame, off_cell
  };
  struct Item {
    Verdict verdict = positive;
    bool vertical = false, undecided = false, zero = false;
  };
  // The volumes in the caller's buffer when it wants them (the streamed check sums them).
  std::vector<double> own_volumes;
  if (volumes.empty()) {
    own_volumes.resize(mesh.simplices.size());
    volumes = own_volumes;
  }
  std::vector<Item> items(mesh.simplices.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, items.size(), 2048), [&](const auto& r) {
    for (std::size_t s = r.begin(); s < r.end(); ++s) {
      std::array<Point4, 5> p;
      for (int i = 0; i < 5; ++i) p[i] = mesh.points[mesh.simplices[s][i]];
      Item& it = items[s];
      // One double determinant gives the volume (simplex_volume4's expression, so the same
      // value) and, where the static filter certifies it, the sign; exact otherwise.
      const FilteredDeterminant det = orient4d_filtered(p[0], p[1], p[2], p[3], p[4]);
      volumes[s] = det.value / 24.0;
      const int certified = table_sign.empty() ? 0 : table_sign[s];
      if (certified == 0 && frame.off_cell_vertex(s) >= 0) {
        it.verdict = off_cell;
        continue;
      }
      const int real = det.certain ? (det.value > 0) - (det.value < 0) : orient4d_exact(p[0], p[1], p[2], p[3], p[4]);
      std::optional<int> table = certified != 0 ? std::optional<int>(certified) : frame.sign(s);
      it.zero = real == 0;
      // Flat at the table's positions: judged a step towards the interpolated positions (the
      // table's lifted-isosurface orientation); where that cannot decide, at its real points.
      it.vertical = table && *table == 0;
      if (it.vertical) {
        const std::optional<int> perturbed = frame.vertical_sign(s, p, node_point);
        it.undecided = !perturbed;
        if (perturbed) table = perturbed;
      }
      if (table && *table < 0 && !(real == 0 && frame.flat_cell(s))) {
        it.verdict = wrong;
        it.vertical = it.undecided = false;
        continue;
      }
      if (real > 0) it.verdict = positive;
      else if (real < 0) it.verdict = table ? inverted : no_frame;
      else it.verdict = forced_zero(s, p) ? zero_forced : zero_unforced;
    }
  });

  auto cell_of = [&](std::size_t s) {
    return s < mesh.simplex_cell.size() ? static_cast<std::int64_t>(mesh.simplex_cell[s]) : -1;
  };
  auto fail = [&](std::size_t s, const std::string& why, double vol) {
    if (c.failures++ > 0) return;
    c.worst = why;  // the simplex is worst_index (so a streamed check can renumber it)
    c.worst_index = static_cast<std::int64_t>(s);
    c.worst_cell = cell_of(s);
    c.worst_value = vol;
  };
  for (std::size_t s = 0; s < items.size(); ++s) {
    const Item& it = items[s];
    const double volume = volumes[s];
    n.total += volume;
    n.zero += it.zero;
    n.vertical += it.vertical;
    n.vertical_undecided += it.undecided;
    switch (it.verdict) {
      case positive: ++n.positive; break;
      case wrong:
        ++n.wrong;
        fail(s, "simplex negative at the table's vertex positions (wrong orientation)", volume);
        break;
      case no_frame:  // no frame to tell interpolation from a wrong orientation: not excused
        ++n.inverted;
        fail(s, "inverted simplex with no table frame to excuse it", volume);
        break;
      case inverted:
        ++n.inverted;
        if (c.failures == 0 && (c.worst_index < 0 || volume < c.worst_value)) {
          c.worst = "most inverted simplex " + std::to_string(s) + " (signed 4-volume " +
                    std::to_string(volume) + ")";
          c.worst_index = static_cast<std::int64_t>(s);
          c.worst_cell = cell_of(s);
          c.worst_value = volume;
        }
        break;
      case zero_forced: ++n.zero_forced; break;
      case zero_unforced: fail(s, "zero-volume simplex not forced by the data", 0.0); break;
      case off_cell:
        ++n.wrong;
        fail(s, "vertex " + std::to_string(frame.off_cell_vertex(s)) +
                    " is not on the simplex's space-time cell",
             volume);
        break;
    }
  }
  c.checked = mesh.simplices.size();
  c.passed = c.failures == 0;
  c.detail = orientation_detail(mesh.simplices.size(), n);
  if (counts_out) *counts_out = n;
  return c;
}

}  // namespace tviv
