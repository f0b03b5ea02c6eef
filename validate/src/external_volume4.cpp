// Checks of a .tv4 that tviv may not have made, against the series it claims (external_volume.hpp).
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "tviv/core/error.hpp"
#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/polytope.hpp"
#include "tviv/geometry/table_entry.hpp"
#include "tviv/validate/external_volume.hpp"

namespace tviv {

namespace {

constexpr double kUnitRoundoff = 0x1p-53;

std::string point_text(const std::array<double, 4>& p) {
  std::ostringstream os;
  os.precision(17);
  os << "(" << p[0] << ", " << p[1] << ", " << p[2] << ", " << p[3] << ")";
  return os.str();
}

std::string key_text(const VertexKey& k) {
  if (k.is_node()) return "node " + std::to_string(k.a);
  return "edge " + std::to_string(k.a) + "-" + std::to_string(k.b) + (k.level ? " beta" : " alpha");
}

// The series' steps, loaded once each as the keys ask for them.
class StepValues {
 public:
  explicit StepValues(const TimeSeries& s) : series_(s) {}
  double at(std::size_t k, std::int64_t n) {
    auto it = steps_.find(k);
    if (it == steps_.end()) it = steps_.emplace(k, series_.values(k)).first;
    return it->second[static_cast<std::size_t>(n)];
  }

 private:
  const TimeSeries& series_;
  std::map<std::size_t, std::vector<double>> steps_;
};

// Whether spatial nodes a and b (a != b) are the ends of one cell edge.
class SpatialEdges {
 public:
  explicit SpatialEdges(const Grid& grid) : grid_(grid) {
    if (const auto* tets = std::get_if<TetrahedralGrid>(&grid)) {
      // Any two nodes of one tetrahedron are joined by one of its edges.
      for (const auto& t : tets->tets)
        for (int i = 0; i < 4; ++i)
          for (int j = i + 1; j < 4; ++j) edges_.emplace_back(std::minmax(t[i], t[j]));
      std::sort(edges_.begin(), edges_.end());
      edges_.erase(std::unique(edges_.begin(), edges_.end()), edges_.end());
    }
  }
  bool contains(std::int64_t a, std::int64_t b) const {
    if (std::holds_alternative<TetrahedralGrid>(grid_))
      return std::binary_search(edges_.begin(), edges_.end(), std::pair{std::min(a, b), std::max(a, b)});
    const Index3 d = grid_dims(grid_);
    auto ijk = [&](std::int64_t n) { return Index3{n % d[0], (n / d[0]) % d[1], n / (d[0] * d[1])}; };
    const Index3 p = ijk(a), q = ijk(b);
    int differing = 0;
    for (int c = 0; c < 3; ++c) {
      const std::int64_t diff = p[c] > q[c] ? p[c] - q[c] : q[c] - p[c];
      if (diff > 1) return false;
      differing += diff == 1;
    }
    return differing == 1;
  }

 private:
  const Grid& grid_;
  std::vector<std::pair<std::int64_t, std::int64_t>> edges_;
};

}  // namespace

double summation_tolerance(std::uint64_t n, double abs_sum) {
  return (static_cast<double>(n) + 8.0) * kUnitRoundoff * abs_sum;
}

ConsistencyCheck check_volume_against(const std::string& name, double total, double expected,
                                      double tolerance, const std::string& what) {
  ConsistencyCheck c;
  c.name = name;
  c.checked = 1;
  const double diff = std::abs(total - expected);
  c.passed = diff <= tolerance;
  c.failures = c.passed ? 0 : 1;
  c.worst_value = total - expected;
  std::ostringstream d;
  d.precision(12);
  d << "total " << total << " vs " << what << " " << expected << " (difference " << total - expected
    << ", tolerance " << tolerance << ")";
  c.detail = d.str();
  if (!c.passed) c.worst = "total volume off by " + std::to_string(total - expected);
  return c;
}

KeyChecks check_vertex_keys4(const SimplexMesh4& mesh, const TimeSeries& series, double alpha,
                             double beta, const std::string& source) {
  KeyChecks out;
  out.keys.name = "values";
  out.positions.name = "positions";
  const Grid& grid = series.grid();
  const auto nodes = static_cast<SpaceTimeNode>(node_count(grid));
  const std::size_t steps = series.step_count();
  if (mesh.keys.size() != mesh.points.size() || mesh.values.size() != mesh.points.size())
    throw InputError(source, "", "the volume has " + std::to_string(mesh.points.size()) +
                                     " points but " + std::to_string(mesh.keys.size()) +
                                     " keys and " + std::to_string(mesh.values.size()) + " values");
  // A simplex using each vertex, to name one with it.
  std::vector<std::int64_t> user(mesh.points.size(), -1);
  for (std::size_t s = mesh.simplices.size(); s-- > 0;)
    for (std::uint32_t v : mesh.simplices[s]) user[v] = static_cast<std::int64_t>(s);
  StepValues values(series);
  const SpatialEdges spatial_edges(grid);
  auto locate = [&](std::size_t v, SpaceTimeNode id, std::array<double, 4>& p, double& f) {
    const std::size_t k = static_cast<std::size_t>(id / nodes);
    if (k >= steps)
      throw InputError(source, "vertex " + std::to_string(v),
                       "its key names space-time node " + std::to_string(id) + ", step " +
                           std::to_string(k + 1) + ", but the data has " + std::to_string(steps) +
                           " steps of " + std::to_string(nodes) +
                           " nodes (is this the data the volume came from?)");
    const auto n = static_cast<std::int64_t>(id % nodes);
    const Vec3 x = relative_node_position(grid, n, mesh.origin);  // as the mesh stores them
    p = {x[0], x[1], x[2], series.time(k)};
    f = values.at(k, n);
  };
  auto fail = [&](ConsistencyCheck& c, std::size_t v, const std::string& what) {
    if (c.failures++ == 0) {
      c.worst = "vertex " + std::to_string(v) + " " + point_text(mesh.points[v]) + " (" +
                key_text(mesh.keys[v]) + "): " + what;
      c.worst_index = user[v];
      c.worst_cell = user[v] >= 0 && static_cast<std::size_t>(user[v]) < mesh.simplex_cell.size()
                         ? static_cast<std::int64_t>(mesh.simplex_cell[static_cast<std::size_t>(user[v])])
                         : -1;
    }
  };
  std::uint64_t within_tolerance = 0;
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    const VertexKey& key = mesh.keys[v];
    std::array<double, 4> pa, pb, expected;
    double fa = 0, fb = 0;
    locate(v, key.a, pa, fa);
    double tolerance_scale[4] = {0, 0, 0, 0};
    if (key.is_node()) {
      expected = pa;
      if (!(alpha <= fa && fa <= beta))
        fail(out.keys, v, "a node with f = " + std::to_string(fa) + " outside [alpha, beta]");
      else if (mesh.values[v] != fa)
        fail(out.keys, v, "carries f = " + std::to_string(mesh.values[v]) + ", the data has " +
                              std::to_string(fa));
    } else {
      locate(v, key.b, pb, fb);
      const double iso = key.level ? beta : alpha;
      const std::size_t ka = static_cast<std::size_t>(key.a / nodes), kb = static_cast<std::size_t>(key.b / nodes);
      const auto na = static_cast<std::int64_t>(key.a % nodes), nb = static_cast<std::int64_t>(key.b % nodes);
      const bool edge = key.a < key.b && key.level <= 1 &&
                        ((ka == kb && spatial_edges.contains(na, nb)) || (na == nb && kb == ka + 1));
      if (!edge)
        fail(out.keys, v, "not a space-time grid edge");
      else if ((fa < iso) == (fb < iso))
        fail(out.keys, v, "the edge's values " + std::to_string(fa) + ", " + std::to_string(fb) +
                              " do not straddle " + std::to_string(iso));
      else if (mesh.values[v] != iso)
        fail(out.keys, v, "a crossing carrying f = " + std::to_string(mesh.values[v]) +
                              ", not its isovalue " + std::to_string(iso));
      // Extraction's formula (extract_interval_volume.cpp add_point), from the lower node.
      const double s = edge_parameter(fa, fb, iso);
      for (int c = 0; c < 4; ++c) {
        expected[c] = pa[c] == pb[c] ? pa[c] : pa[c] + s * (pb[c] - pa[c]);
        tolerance_scale[c] = std::abs(pa[c]) + std::abs(pb[c]);
      }
    }
    const auto& p = mesh.points[v];
    if (p == expected) continue;
    double deviation = 0;
    bool within = true;
    for (int c = 0; c < 4; ++c) {
      const double d = std::abs(p[c] - expected[c]);
      deviation = std::max(deviation, d);
      within = within && d <= kPositionUlps * kUnitRoundoff * tolerance_scale[c];
    }
    if (within) {
      ++within_tolerance;
      out.max_position_deviation = std::max(out.max_position_deviation, deviation);
    } else {
      fail(out.positions, v, "its key puts it at " + point_text(expected) + " (" +
                                 std::to_string(deviation) + " away)");
    }
  }
  for (ConsistencyCheck* c : {&out.keys, &out.positions}) {
    c->checked = mesh.points.size();
    c->passed = c->failures == 0;
  }
  std::ostringstream dk, dp;
  dk << mesh.points.size() << " vertices' keys and values against the data: " << out.keys.failures
     << " not a node inside [alpha, beta] or a crossing at alpha or beta of a grid edge";
  dp << mesh.points.size() << " positions recomputed from their keys: "
     << mesh.points.size() - within_tolerance - out.positions.failures << " bitwise, "
     << within_tolerance << " within " << kPositionUlps << " roundings, " << out.positions.failures
     << " moved";
  out.keys.detail = dk.str();
  out.positions.detail = dp.str();
  return out;
}

namespace {

// 3-volume of a tetrahedron in 4D: sqrt(det(E^T E)) / 6 (Gram determinant of its edges).
double tet_volume_in_4d(const std::array<std::array<double, 4>, 4>& p) {
  double e[3][4];
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 4; ++c) e[i][c] = p[i + 1][c] - p[0][c];
  double g[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      g[i][j] = 0;
      for (int c = 0; c < 4; ++c) g[i][j] += e[i][c] * e[j][c];
    }
  const double det = g[0][0] * (g[1][1] * g[2][2] - g[1][2] * g[2][1]) -
                     g[0][1] * (g[1][0] * g[2][2] - g[1][2] * g[2][0]) +
                     g[0][2] * (g[1][0] * g[2][1] - g[1][1] * g[2][0]);
  return std::sqrt(std::max(det, 0.0)) / 6.0;
}

struct VolumeSums {
  double total = 0, abs_sum = 0;
};

VolumeSums volume_sums(const SimplexMesh4& m) {
  VolumeSums s;
  for (const auto& simplex : m.simplices) {
    const double v = simplex_volume4(m.points[simplex[0]], m.points[simplex[1]], m.points[simplex[2]],
                                     m.points[simplex[3]], m.points[simplex[4]]);
    s.total += v;
    s.abs_sum += std::abs(v);
  }
  return s;
}

// Total 3-volume of the facets used once (the boundary): how much the 4-volume can move when the
// vertices move by up to a given distance.
double boundary_volume(const SimplexMesh4& m) {
  const auto facets = sorted_facets(m);
  double sum = 0;
  for (std::size_t i = 0; i < facets.size();) {
    std::size_t j = i + 1;
    while (j < facets.size() && facets[j].v == facets[i].v) ++j;
    if (j - i == 1) {
      std::array<std::array<double, 4>, 4> p;
      for (int v = 0; v < 4; ++v) p[v] = m.points[facets[i].v[v]];
      sum += tet_volume_in_4d(p);
    }
    i = j;
  }
  return sum;
}

}  // namespace

ConsistencyReport validate_external_volume4(const SimplexMesh4& mesh, const TimeSeries& series,
                                            double alpha, double beta,
                                            const ExternalVolumeOptions& options) {
  if (!(alpha <= beta)) throw InputError("", "--alpha/--beta", "alpha must not exceed beta");
  if (series.step_count() < 2)
    throw InputError(options.source, "", "a 4D volume needs data of at least two time steps");
  ConsistencyReport r;
  r.simplices = mesh.simplices.size();
  r.vertices = mesh.points.size();
  // Keys first: they throw when the volume does not fit the data, before any other check runs.
  KeyChecks keys = check_vertex_keys4(mesh, series, alpha, beta, options.source);
  const VolumeContext ctx = volume_context(series, 0, series.step_count() - 1, alpha, beta);
  const BoundaryClassifier classifier(ctx.grid, ctx.first_step, ctx.last_step, alpha, beta);
  r.checks.push_back(check_facets(mesh, classifier, &r.facets));
  r.checks.push_back(check_simplex_orientations(mesh, ctx, &r.volumes));
  r.checks.push_back(std::move(keys.keys));
  r.checks.push_back(std::move(keys.positions));
  const VolumeSums own = volume_sums(mesh);
  // Vertices off extraction's positions by up to d move the total by at most d times the
  // boundary's 3-volume (interior facets cancel).
  const double moved = keys.max_position_deviation > 0
                           ? 2.0 * keys.max_position_deviation * boundary_volume(mesh)
                           : 0.0;
  if (options.expected_volume) {
    const double tol = summation_tolerance(mesh.simplices.size(), own.abs_sum) + moved +
                       summation_tolerance(0, std::abs(*options.expected_volume)) +
                       options.volume_relative_tolerance * std::abs(*options.expected_volume);
    r.checks.push_back(check_volume_against("volume", own.total, *options.expected_volume, tol,
                                            options.expected_volume_what));
  }
  if (options.compare_with_extraction) {
    const bool hex = cell_kind(series.grid()) == CellKind::Hexahedron;
    std::unique_ptr<IntervalTable> made;
    if (!options.table) made = make_interval_table(hex ? make_cube(4) : make_prism(make_simplex(3)));
    ExtractTables tables;
    (hex ? tables.cube4 : tables.prism) = options.table ? options.table : made.get();
    ExtractOptions eo;
    eo.alpha = alpha;
    eo.beta = beta;
    const SimplexMesh4 ref = extract_interval_volume(series, tables, eo);
    const VolumeSums theirs = volume_sums(ref);
    // Points stored relative to another origin than extraction's (a version 1 or 2 .tv4 of a grid
    // away from (0, 0, 0) holds absolute points) are rounded at their own coordinates' scale:
    // each up to a rounding of its largest world coordinate from extraction's (meshes.hpp).
    double world = 0;
    if (mesh.origin != ref.origin)
      for (const auto& p : mesh.points)
        for (int c = 0; c < 3; ++c) world = std::max(world, std::abs(mesh.origin[c] + p[c]));
    const double rebased = 2.0 * kUnitRoundoff * world * (world > 0 ? boundary_volume(mesh) : 0.0);
    const double tol = summation_tolerance(mesh.simplices.size(), own.abs_sum) +
                       summation_tolerance(ref.simplices.size(), theirs.abs_sum) + moved + rebased +
                       options.volume_relative_tolerance * std::abs(theirs.total);
    r.checks.push_back(check_volume_against(
        "volume_vs_extraction", own.total, theirs.total, tol,
        "tviv's extraction (" + std::to_string(ref.simplices.size()) + " simplices)"));
  }
  return r;
}

}  // namespace tviv
