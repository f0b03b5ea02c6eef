// Checks of a tetrahedral 3D interval volume another program wrote, against one step of the data
// (external_volume.hpp). Orientations by tviv's predicates (orientation_predicates.hpp).
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <charconv>

#include "external_volume_cells.hpp"
#include "tviv/core/error.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/orientation_predicates.hpp"
#include "tviv/geometry/polytope.hpp"
#include "tviv/validate/external_volume.hpp"

namespace tviv {

namespace {


std::string point_text(const Vec3& p) {
  std::ostringstream os;
  os.precision(17);
  os << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return os.str();
}

std::string tet_text(const std::vector<Vec3>& pts, const std::array<std::uint32_t, 4>& t,
                     std::size_t index) {
  std::string s = "tetrahedron " + std::to_string(index) + " [";
  for (int i = 0; i < 4; ++i) s += (i ? " " : "") + point_text(pts[t[i]]);
  return s + "]";
}

// Trilinear interpolation of a regular grid's values, and each point's value tolerance.
class RegularField {
 public:
  RegularField(const RegularGrid& g, std::span<const double> values, double roundoff)
      : g_(g), f_(values), roundoff_(roundoff) {}

  // Value at p (inside the grid's bounds) and the tolerance for it: each coordinate is exact to
  // `roundoff` of its magnitude, which moves f by at most the cell's value range times
  // |x_c| roundoff / h_c; doubled, plus the rounding of the interpolation itself.
  std::pair<double, double> at(const Vec3& p) const {
    std::int64_t i[3];
    double w[3];
    double moved = 0;
    for (int c = 0; c < 3; ++c) {
      const double u = (p[c] - g_.origin[c]) / g_.spacing[c];
      const std::int64_t cells = std::max<std::int64_t>(g_.dims[c] - 1, 0);
      i[c] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(u)), 0,
                                      std::max<std::int64_t>(cells - 1, 0));
      w[c] = cells == 0 ? 0.0 : std::clamp(u - static_cast<double>(i[c]), 0.0, 1.0);
      moved += std::abs(p[c]) * roundoff_ / g_.spacing[c];
    }
    double v = 0, lo = INFINITY, hi = -INFINITY, mag = 0;
    for (int corner = 0; corner < 8; ++corner) {
      std::int64_t q[3];
      double weight = 1;
      for (int c = 0; c < 3; ++c) {
        const int bit = corner >> c & 1;
        q[c] = std::min(i[c] + bit, g_.dims[c] - 1);
        weight *= bit ? w[c] : 1.0 - w[c];
      }
      const double f = f_[static_cast<std::size_t>(structured_node(g_.dims, q[0], q[1], q[2]))];
      v += weight * f;
      lo = std::min(lo, f);
      hi = std::max(hi, f);
      mag = std::max(mag, std::abs(f));
    }
    return {v, 2.0 * moved * (hi - lo) + 16.0 * 0x1p-53 * mag};
  }

 private:
  const RegularGrid& g_;
  std::span<const double> f_;
  double roundoff_;
};

struct Triangle {
  std::array<std::uint32_t, 3> v;  // sorted
  std::uint32_t tet;
  std::int8_t sign;  // orientation of the face seen from outside, relative to the sorted order
  bool operator<(const Triangle& o) const { return v != o.v ? v < o.v : tet < o.tet; }
};

// Parity of the permutation sorting three values.
int sort3(std::array<std::uint32_t, 3>& a) {
  int sign = 1;
  if (a[0] > a[1]) std::swap(a[0], a[1]), sign = -sign;
  if (a[1] > a[2]) std::swap(a[1], a[2]), sign = -sign;
  if (a[0] > a[1]) std::swap(a[0], a[1]), sign = -sign;
  return sign;
}

// Where the cell table puts each vertex: a vertex on a grid edge (exactly two coordinates on grid
// planes, compared as stored: rounded to float for Float32 files) at the edge's middle; any other
// vertex where it is.
std::vector<Vec3> table_positions(const RegularGrid& g, const std::vector<Vec3>& pts, bool float32) {
  std::vector<Vec3> out = pts;
  for (Vec3& p : out) {
    int free_axis = -1, on_planes = 0;
    for (int c = 0; c < 3; ++c) {
      const double u = std::round((p[c] - g.origin[c]) / g.spacing[c]);
      double plane = g.origin[c] + g.spacing[c] * u;  // node_position's formula
      if (float32) plane = static_cast<double>(static_cast<float>(plane));
      if (plane == p[c]) ++on_planes;
      else free_axis = c;
    }
    if (on_planes != 2) continue;
    const double i = std::floor((p[free_axis] - g.origin[free_axis]) / g.spacing[free_axis]);
    p[free_axis] = g.origin[free_axis] + g.spacing[free_axis] * (i + 0.5);
  }
  return out;
}

}  // namespace

namespace {

// Significant digits of the shortest decimal that reads back as x (0 for 0).
int shortest_digits(double x) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  int digits = 0, pending_zeros = 0;
  bool started = false;
  for (const char* c = buf; c != end && *c != 'e' && *c != 'E'; ++c) {
    if (*c < '0' || *c > '9') continue;
    if (*c == '0') {
      if (started) ++pending_zeros;  // trailing zeros of an integer part count only if followed
      continue;
    }
    started = true;
    digits += pending_zeros + 1;
    pending_zeros = 0;
  }
  return digits;
}

}  // namespace

CoordinatePrecision coordinate_precision(std::span<const Vec3> points) {
  bool all_float = true;
  int digits = 0;
  for (const Vec3& p : points)
    for (double c : p) {
      all_float = all_float && static_cast<double>(static_cast<float>(c)) == c;
      digits = std::max(digits, shortest_digits(c));
    }
  if (all_float) return {0x1p-24, "Float32"};
  // A double needs 16 or 17 digits in general; every coordinate shorter than that says the file
  // held decimals of that many digits (a legacy ASCII .vtk prints floats with 6).
  if (digits <= 15) {
    return {std::max(0x1p-53, 5.0 * std::pow(10.0, -digits)),
            "decimal, " + std::to_string(digits) + " significant digits"};
  }
  return {0x1p-53, "Float64"};
}

double coordinate_roundoff(std::span<const Vec3> points) { return coordinate_precision(points).roundoff; }

ConsistencyReport validate_external_volume3(const TetrahedralGrid& in, const Grid& grid,
                                            std::span<const double> values, double alpha,
                                            double beta, const ExternalVolumeOptions& options) {
  const std::string& source = options.source;
  if (!(alpha <= beta)) throw InputError("", "--alpha/--beta", "alpha must not exceed beta");
  const auto* regular = std::get_if<RegularGrid>(&grid);
  ConsistencyReport r;
  // Vertices merged by exact coordinates, numbered by first use.
  std::vector<Vec3> pts;
  std::vector<std::uint32_t> id(in.points.size());
  {
    std::map<Vec3, std::uint32_t> index;
    for (std::size_t i = 0; i < in.points.size(); ++i) {
      auto [it, added] = index.try_emplace(in.points[i], static_cast<std::uint32_t>(pts.size()));
      if (added) pts.push_back(in.points[i]);
      id[i] = it->second;
    }
  }
  std::vector<std::array<std::uint32_t, 4>> tets(in.tets.size());
  std::vector<bool> collapsed(in.tets.size(), false);
  std::uint64_t collapsed_count = 0;
  for (std::size_t t = 0; t < in.tets.size(); ++t) {
    for (int j = 0; j < 4; ++j) tets[t][j] = id[static_cast<std::size_t>(in.tets[t][j])];
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) collapsed[t] = collapsed[t] || tets[t][i] == tets[t][j];
    collapsed_count += collapsed[t];
  }
  r.simplices = tets.size();
  r.vertices = pts.size();
  const auto box = grid_bounds(grid);
  for (std::size_t v = 0; v < pts.size(); ++v)
    for (int c = 0; c < 3; ++c)
      if (!(pts[v][c] >= box[0][c] && pts[v][c] <= box[1][c]))
        throw InputError(source, "point " + point_text(pts[v]),
                         "outside the data's bounds " + point_text(box[0]) + " to " +
                             point_text(box[1]) + " (is this the data the volume came from?)");
  const CoordinatePrecision precision = coordinate_precision(pts);
  const double roundoff = precision.roundoff;
  // Per vertex: the field and its tolerance, where a cell table would put it, and (on a
  // curvilinear or tetrahedral grid) its site on the grid.
  std::vector<double> f(pts.size()), ftol(pts.size());
  std::vector<Vec3> table_pts;
  std::vector<detail::GridSite> sites;
  std::optional<detail::CellLocator> locator;
  if (regular) {
    const RegularField field(*regular, values, roundoff);
    for (std::size_t v = 0; v < pts.size(); ++v) std::tie(f[v], ftol[v]) = field.at(pts[v]);
    table_pts = table_positions(*regular, pts, roundoff > 0x1p-30);
  } else {
    locator.emplace(grid, values, roundoff);
    sites.resize(pts.size());
    table_pts.resize(pts.size());
    for (std::size_t v = 0; v < pts.size(); ++v) {
      const auto site = locator->locate(pts[v]);
      if (!site)
        throw InputError(source, "point " + point_text(pts[v]),
                         "inside no cell of the data's " + grid_kind_name(grid_kind(grid)) +
                             " grid (is this the data the volume came from?)");
      sites[v] = *site;
      std::tie(f[v], ftol[v]) = locator->value(sites[v], pts[v]);
      table_pts[v] = locator->table_position(sites[v], pts[v]);
    }
  }

  // Orientation: exact orient3d (+1 for (0, e0, e1, e2)). Interpolation
  // can invert a tetrahedron that the cell table made positive (a crossing near one end of its
  // edge, another near the other end), so an inverted one is tested again at the table's own
  // vertex positions: a crossing at the middle of its grid edge, a node where it is. Negative
  // there too, it is wrong (a flipped cell): that fails; positive or flat there, it is counted.
  {
    ConsistencyCheck c;
    c.name = "orientations";
    c.worst_kind = "tet";
    auto orient = [&](const std::vector<Vec3>& at, const std::array<std::uint32_t, 4>& t) {
      auto P = [&](int j) { return std::array<double, 3>{at[t[j]][0], at[t[j]][1], at[t[j]][2]}; };
      return orient3d(P(0), P(1), P(2), P(3));
    };
    std::uint64_t zero = 0, by_interpolation = 0;
    for (std::size_t t = 0; t < tets.size(); ++t) {
      const int o = orient(pts, tets[t]);
      if (o > 0) continue;
      if (o == 0) {
        ++zero;  // collapsed ones among them
        continue;
      }
      if (orient(table_pts, tets[t]) >= 0) {
        ++by_interpolation;
        continue;
      }
      if (c.failures++ == 0) {
        c.worst = "inverted " + tet_text(pts, tets[t], t) + " (inverted at the cell table's vertex positions too)";
        c.worst_index = static_cast<std::int64_t>(t);
      }
    }
    c.checked = tets.size();
    c.passed = c.failures == 0;
    c.detail = std::to_string(tets.size()) + " tetrahedra: " +
               std::to_string(tets.size() - c.failures - zero - by_interpolation) + " positive, " +
               std::to_string(c.failures) + " inverted, " + std::to_string(by_interpolation) +
               " inverted by interpolation only, " + std::to_string(zero) +
               " zero-volume (" + std::to_string(collapsed_count) +
               " of them collapsed: a repeated vertex); the last two counted, not failed";
    r.checks.push_back(std::move(c));
  }

  // Facets.
  double boundary_area = 0;
  {
    ConsistencyCheck c;
    c.name = "facets";
    c.worst_kind = "tet";
    std::vector<Triangle> tris;
    tris.reserve(tets.size() * 4);
    // Face i of tet (0 1 2 3), opposite vertex i, oriented outwards for a positive tet.
    static const int faces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
    for (std::size_t t = 0; t < tets.size(); ++t)
      for (const auto& fc : faces) {
        if (collapsed[t]) break;  // its boundary cancels (external_volume.hpp)
        std::array<std::uint32_t, 3> v{tets[t][fc[0]], tets[t][fc[1]], tets[t][fc[2]]};
        const int sign = sort3(v);
        tris.push_back({v, static_cast<std::uint32_t>(t), static_cast<std::int8_t>(sign)});
      }
    std::sort(tris.begin(), tris.end());
    std::uint64_t distinct = 0, interior = 0, on_alpha = 0, on_beta = 0, on_grid = 0;
    int worst_rank = 0;
    auto offend = [&](int rank, const Triangle& tr, const std::string& what) {
      ++c.failures;
      if (rank > worst_rank || (rank == worst_rank && tr.tet < c.worst_index)) {
        worst_rank = rank;
        c.worst = "triangle " + point_text(pts[tr.v[0]]) + " " + point_text(pts[tr.v[1]]) + " " +
                  point_text(pts[tr.v[2]]) + " of " + tet_text(pts, tets[tr.tet], tr.tet) + ": " +
                  what;
        c.worst_index = tr.tet;
      }
    };
    auto on_level = [&](const Triangle& tr, double iso) {
      for (std::uint32_t v : tr.v)
        if (!(std::abs(f[v] - iso) <= ftol[v])) return false;
      return true;
    };
    auto on_box = [&](const Triangle& tr) {
      if (locator) return locator->on_boundary({&sites[tr.v[0]], &sites[tr.v[1]], &sites[tr.v[2]]});
      for (int side = 0; side < 2; ++side)
        for (int axis = 0; axis < 3; ++axis)
          if (pts[tr.v[0]][axis] == box[side][axis] && pts[tr.v[1]][axis] == box[side][axis] &&
              pts[tr.v[2]][axis] == box[side][axis])
            return true;
      return false;
    };
    for (std::size_t i = 0; i < tris.size();) {
      std::size_t j = i + 1;
      while (j < tris.size() && tris[j].v == tris[i].v) ++j;
      ++distinct;
      const std::size_t uses = j - i;
      if (uses > 2) {
        offend(3, tris[i], "used by " + std::to_string(uses) + " tetrahedra");
      } else if (uses == 2) {
        ++interior;
        if (tris[i].sign == tris[i + 1].sign) offend(1, tris[i], "shared with the same orientation");
      } else {
        const Triangle& tr = tris[i];
        const bool a = on_level(tr, alpha), b = on_level(tr, beta), g = on_box(tr);
        on_alpha += a;
        on_beta += b;
        on_grid += g;
        if (!a && !b && !g) offend(2, tr, "used once but on no boundary (a crack)");
        const Vec3 &p = pts[tr.v[0]], &q = pts[tr.v[1]], &s = pts[tr.v[2]];
        const Vec3 e1{q[0] - p[0], q[1] - p[1], q[2] - p[2]}, e2{s[0] - p[0], s[1] - p[1], s[2] - p[2]};
        const Vec3 n{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                     e1[0] * e2[1] - e1[1] * e2[0]};
        boundary_area += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      }
      i = j;
    }
    c.checked = distinct;
    c.passed = c.failures == 0;
    std::ostringstream d;
    d << distinct << " triangles: " << interior << " interior, boundary alpha " << on_alpha
      << ", beta " << on_beta << ", grid " << on_grid << "; " << c.failures << " offending; "
      << collapsed_count << " collapsed tetrahedra left out";
    c.detail = d.str();
    r.checks.push_back(std::move(c));
  }

  // Values at the vertices.
  {
    ConsistencyCheck c;
    c.name = "values";
    for (std::size_t v = 0; v < pts.size(); ++v) {
      if (f[v] >= alpha - ftol[v] && f[v] <= beta + ftol[v]) continue;
      if (c.failures++ == 0) {
        std::ostringstream os;
        os.precision(12);
        os << "vertex " << v << " " << point_text(pts[v]) << ": the data interpolates to "
           << f[v] << ", outside [" << alpha << ", " << beta << "] by more than " << ftol[v];
        c.worst = os.str();
        c.worst_value = f[v];
      }
    }
    c.checked = pts.size();
    c.passed = c.failures == 0;
    c.detail = std::to_string(pts.size()) + " vertices (merged by exact coordinates from " +
               std::to_string(in.points.size()) + " points; coordinates " + precision.what + "): " +
               std::to_string(c.failures) + " outside [alpha, beta]";
    r.checks.push_back(std::move(c));
  }

  // Volume against tviv's 3D interval volume of the same values.
  {
    double total = 0, abs_sum = 0;
    for (const auto& t : tets) {
      const double v = tet_volume3(pts[t[0]], pts[t[1]], pts[t[2]], pts[t[3]]);
      total += v;
      abs_sum += std::abs(v);
    }
    std::unique_ptr<IntervalTable> made;
    if (!options.table)
      made = make_interval_table(cell_kind(grid) == CellKind::Hexahedron ? make_cube(3) : make_simplex(3));
    const TetMesh3 ref =
        extract_interval_volume_3d(grid, values, alpha, beta, options.table ? *options.table : *made);
    double ref_total = 0, ref_abs = 0;
    for (const auto& t : ref.tets) {
      const double v = tet_volume3(ref.points[t[0]], ref.points[t[1]], ref.points[t[2]], ref.points[t[3]]);
      ref_total += v;
      ref_abs += std::abs(v);
    }
    // Each vertex is exact to `roundoff` of its largest coordinate magnitude; moving the vertices
    // by up to d changes the total by at most d times the boundary's area (interior faces
    // cancel), with d = sqrt(3) * roundoff * max |x|. Plus both sums' rounding.
    double max_coord = 0;
    for (const Vec3& p : pts)
      for (double x : p) max_coord = std::max(max_coord, std::abs(x));
    const double tol = std::sqrt(3.0) * roundoff * max_coord * boundary_area +
                       summation_tolerance(tets.size(), abs_sum) +
                       summation_tolerance(ref.tets.size(), ref_abs) +
                       options.volume_relative_tolerance * std::abs(ref_total);
    r.checks.push_back(check_volume_against(
        "volume_vs_extraction", total, ref_total, tol,
        "tviv's 3D interval volume (" + std::to_string(ref.tets.size()) + " tetrahedra)"));
  }
  return r;
}

}  // namespace tviv
