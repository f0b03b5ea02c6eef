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
#include "tviv/geometry/extract_io.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/validate/consistency_stream.hpp"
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

// The series' steps as the keys ask for them; at most kHeld at once (a pair's keys name two
// steps, so a volume read pair by pair loads each step about once and holds three).
class StepValues {
 public:
  explicit StepValues(const TimeSeries& s) : series_(s) {}
  double at(std::size_t k, std::int64_t n) {
    auto it = steps_.find(k);
    if (it == steps_.end()) {
      if (steps_.size() >= kHeld) steps_.erase(k < steps_.begin()->first ? std::prev(steps_.end()) : steps_.begin());
      it = steps_.emplace(k, series_.values(k)).first;
    }
    return it->second[static_cast<std::size_t>(n)];
  }
  static constexpr std::size_t kHeld = 3;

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

struct VertexKeyChecker::Impl {
  const TimeSeries& series;
  double alpha, beta;
  std::string source;
  SpaceTimeNode nodes;
  std::size_t steps;
  StepValues values;
  SpatialEdges spatial_edges;
  KeyChecks out;
  std::uint64_t points = 0, within_tolerance = 0;
  Impl(const TimeSeries& s, double a, double b, std::string src)
      : series(s), alpha(a), beta(b), source(std::move(src)),
        nodes(static_cast<SpaceTimeNode>(node_count(s.grid()))), steps(s.step_count()),
        values(s), spatial_edges(s.grid()) {
    out.keys.name = "values";
    out.positions.name = "positions";
  }
};

VertexKeyChecker::VertexKeyChecker(const TimeSeries& series, double alpha, double beta,
                                   const std::string& source)
    : impl_(std::make_unique<Impl>(series, alpha, beta, source)) {}
VertexKeyChecker::~VertexKeyChecker() = default;

std::vector<double> VertexKeyChecker::add(const SimplexMesh4& mesh, std::uint64_t first_point,
                                          std::uint64_t first_simplex) {
  Impl& im = *impl_;
  KeyChecks& out = im.out;
  const Grid& grid = im.series.grid();
  const SpaceTimeNode nodes = im.nodes;
  const std::string& source = im.source;
  const double alpha = im.alpha, beta = im.beta;
  if (mesh.keys.size() != mesh.points.size() || mesh.values.size() != mesh.points.size())
    throw InputError(source, "", "the volume has " + std::to_string(mesh.points.size()) +
                                     " points but " + std::to_string(mesh.keys.size()) +
                                     " keys and " + std::to_string(mesh.values.size()) + " values");
  // The first simplex using each vertex (of this piece's), to name one with it.
  std::vector<std::int64_t> user(mesh.points.size(), -1);
  for (std::size_t s = mesh.simplices.size(); s-- > 0;)
    for (std::uint32_t g : mesh.simplices[s])
      if (g >= first_point && g - first_point < mesh.points.size()) user[g - first_point] = static_cast<std::int64_t>(s);
  auto locate = [&](std::size_t v, SpaceTimeNode id, std::array<double, 4>& p, double& f) {
    const std::size_t k = static_cast<std::size_t>(id / nodes);
    if (k >= im.steps)
      throw InputError(source, "vertex " + std::to_string(first_point + v),
                       "its key names space-time node " + std::to_string(id) + ", step " +
                           std::to_string(k + 1) + ", but the data has " + std::to_string(im.steps) +
                           " steps of " + std::to_string(nodes) +
                           " nodes (is this the data the volume came from?)");
    const auto n = static_cast<std::int64_t>(id % nodes);
    const Vec3 x = relative_node_position(grid, n, mesh.origin);  // as the mesh stores them
    p = {x[0], x[1], x[2], im.series.time(k)};
    f = im.values.at(k, n);
  };
  auto fail = [&](ConsistencyCheck& c, std::size_t v, const std::string& what) {
    if (c.failures++ == 0) {
      c.worst = "vertex " + std::to_string(first_point + v) + " " + point_text(mesh.points[v]) + " (" +
                key_text(mesh.keys[v]) + "): " + what;
      c.worst_index = user[v] >= 0 ? static_cast<std::int64_t>(first_simplex) + user[v] : -1;
      c.worst_cell = user[v] >= 0 && static_cast<std::size_t>(user[v]) < mesh.simplex_cell.size()
                         ? static_cast<std::int64_t>(mesh.simplex_cell[static_cast<std::size_t>(user[v])])
                         : -1;
    }
  };
  std::vector<double> deviations(mesh.points.size(), 0.0);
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
                        ((ka == kb && im.spatial_edges.contains(na, nb)) || (na == nb && kb == ka + 1));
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
      ++im.within_tolerance;
      out.max_position_deviation = std::max(out.max_position_deviation, deviation);
      deviations[v] = deviation;
    } else {
      fail(out.positions, v, "its key puts it at " + point_text(expected) + " (" +
                                 std::to_string(deviation) + " away)");
    }
  }
  im.points += mesh.points.size();
  return deviations;
}

KeyChecks VertexKeyChecker::finish() {
  Impl& im = *impl_;
  KeyChecks out = std::move(im.out);
  for (ConsistencyCheck* c : {&out.keys, &out.positions}) {
    c->checked = im.points;
    c->passed = c->failures == 0;
  }
  std::ostringstream dk, dp;
  dk << im.points << " vertices' keys and values against the data: " << out.keys.failures
     << " not a node inside [alpha, beta] or a crossing at alpha or beta of a grid edge";
  dp << im.points << " positions recomputed from their keys: "
     << im.points - im.within_tolerance - out.positions.failures << " bitwise, "
     << im.within_tolerance << " within " << kPositionUlps << " roundings, " << out.positions.failures
     << " moved";
  out.keys.detail = dk.str();
  out.positions.detail = dp.str();
  return out;
}

KeyChecks check_vertex_keys4(const SimplexMesh4& mesh, const TimeSeries& series, double alpha,
                             double beta, const std::string& source) {
  VertexKeyChecker checker(series, alpha, beta, source);
  checker.add(mesh, 0, 0);
  return checker.finish();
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

namespace {

// tviv's own extraction of the series, summed piece by piece (the pieces are not kept): the
// reference of volume_vs_extraction.
struct ReferenceSums {
  VolumeSums sums;
  std::uint64_t simplices = 0;
};

ReferenceSums extraction_sums(const TimeSeries& series, double alpha, double beta,
                              const IntervalTable* table) {
  GridTables made;
  if (!table) made = make_grid_tables(series.grid());
  ExtractTables tables = made.view();
  if (table) (cell_kind(series.grid()) == CellKind::Hexahedron ? tables.cube4 : tables.prism) = table;
  const ExtractOptions eo = interval_options(alpha, beta);
  ReferenceSums out;
  // The previous piece's points, which a piece's simplices may name.
  std::vector<std::array<double, 4>> previous;
  std::uint64_t previous_first = 0;
  extract_interval_volume_streaming(series, tables, eo, [&](const ExtractedPiece& piece) {
    const SimplexMesh4& m = piece.mesh;
    auto at = [&](std::uint32_t g) -> const std::array<double, 4>& {
      return g >= piece.first_point ? m.points[g - piece.first_point] : previous[g - previous_first];
    };
    for (const auto& s : m.simplices) {
      const double v = simplex_volume4(at(s[0]), at(s[1]), at(s[2]), at(s[3]), at(s[4]));
      out.sums.total += v;
      out.sums.abs_sum += std::abs(v);
    }
    out.simplices += m.simplices.size();
    previous = m.points;
    previous_first = piece.first_point;
  });
  return out;
}

// The volume checks on a volume's total (summed in simplex order), given how far its vertices
// may be from extraction's positions (`moved`: the bound on the total's change).
// Points stored relative to another origin than extraction's (a version 1 or 2 .tv4 of a grid
// away from (0, 0, 0) holds absolute points) are rounded at their own coordinates' scale: each
// up to a rounding of its largest world coordinate from extraction's (meshes.hpp). The bound on
// how far that moves the volume: twice that rounding times the boundary 3-volume.
double rebased_bound(const SimplexMesh4& mesh, const TimeSeries& series) {
  const Vec3 o = position_origin(series.grid());
  if (mesh.origin == MeshOrigin{o[0], o[1], o[2]}) return 0.0;
  double world = 0;
  for (const auto& p : mesh.points)
    for (int c = 0; c < 3; ++c) world = std::max(world, std::abs(mesh.origin[c] + p[c]));
  return world > 0 ? 2.0 * kUnitRoundoff * world * boundary_volume(mesh) : 0.0;
}

void add_volume_checks(ConsistencyReport& r, const VolumeSums& own, std::uint64_t simplices,
                       double moved, const TimeSeries& series, double alpha, double beta,
                       const ExternalVolumeOptions& options) {
  if (options.expected_volume) {
    const double tol = summation_tolerance(simplices, own.abs_sum) + moved +
                       summation_tolerance(0, std::abs(*options.expected_volume)) +
                       options.volume_relative_tolerance * std::abs(*options.expected_volume);
    r.checks.push_back(check_volume_against("volume", own.total, *options.expected_volume, tol,
                                            options.expected_volume_what));
  }
  if (options.compare_with_extraction) {
    const ReferenceSums ref = extraction_sums(series, alpha, beta, options.table);
    const double tol = summation_tolerance(simplices, own.abs_sum) +
                       summation_tolerance(ref.simplices, ref.sums.abs_sum) + moved +
                       options.volume_relative_tolerance * std::abs(ref.sums.total);
    r.checks.push_back(check_volume_against(
        "volume_vs_extraction", own.total, ref.sums.total, tol,
        "tviv's extraction (" + std::to_string(ref.simplices) + " simplices)"));
  }
}

void check_arguments(const TimeSeries& series, double alpha, double beta, const std::string& source) {
  if (!(alpha <= beta)) throw InputError("", "--alpha/--beta", "alpha must not exceed beta");
  if (series.step_count() < 2)
    throw InputError(source, "", "a 4D volume needs data of at least two time steps");
}

}  // namespace

ConsistencyReport validate_external_volume4(const SimplexMesh4& mesh, const TimeSeries& series,
                                            double alpha, double beta,
                                            const ExternalVolumeOptions& options) {
  check_arguments(series, alpha, beta, options.source);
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
  // Vertices off extraction's positions by up to d move the total by at most d times the
  // boundary's 3-volume (interior facets cancel).
  const double moved = keys.max_position_deviation > 0
                           ? 2.0 * keys.max_position_deviation * boundary_volume(mesh)
                           : 0.0;
  add_volume_checks(r, volume_sums(mesh), mesh.simplices.size(), moved + rebased_bound(mesh, series),
                    series, alpha, beta, options);
  return r;
}

namespace {

// One step pair of a .tv4: its simplices [begin, end) and its own points [first_point, next).
struct PairRange {
  std::uint64_t begin = 0, end = 0, first_point = 0, points_end = 0;
};

constexpr std::uint64_t kBlock = 1 << 16;  // simplices read at a time in the first pass

// The pairs of a file in tviv's order, or why it is not in that order.
std::vector<PairRange> pair_ranges(SimplexMeshFileReader& in, std::uint64_t cells_per_step,
                                   std::size_t pairs, std::string& why_not) {
  std::vector<PairRange> out(pairs);
  std::vector<std::uint64_t> max_point(pairs, 0);
  std::vector<bool> any(pairs, false);
  SimplexMesh4 block;
  std::uint64_t pair = 0;
  for (std::uint64_t first = 0; first < in.simplices(); first += kBlock) {
    const std::uint64_t n = std::min(kBlock, in.simplices() - first);
    in.read_simplices(first, n, block);
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::uint64_t k = block.simplex_cell[i] / cells_per_step;
      if (k >= pairs || k < pair) {
        why_not = "simplex " + std::to_string(first + i) + "'s cell " +
                  std::to_string(block.simplex_cell[i]) +
                  (k >= pairs ? " names no step pair of the data" : " is of an earlier step pair than the simplex before it");
        return {};
      }
      pair = k;
      if (!any[k]) out[k].begin = first + i, any[k] = true;
      out[k].end = first + i + 1;
      for (std::uint32_t v : block.simplices[i]) max_point[k] = std::max<std::uint64_t>(max_point[k], v + 1ull);
    }
  }
  std::uint64_t points = 0, simplices = 0;
  for (std::size_t k = 0; k < pairs; ++k) {
    if (!any[k]) out[k].begin = out[k].end = simplices;
    simplices = out[k].end;
    out[k].first_point = points;
    points = std::max(points, max_point[k]);
    out[k].points_end = points;
  }
  out.back().points_end = in.points();  // points no simplex names go with the last pair
  return out;
}

// Whether pair k's simplices name only its own points or the previous pair's on step k, and
// have every vertex key on steps k, k + 1 (so that pairs share facets only on their common step,
// which StreamingConsistency assumes).
bool pair_is_streamable(const SimplexMesh4& own, const SimplexMesh4& previous, const PairRange& r,
                        const PairRange* before, std::size_t k, SpaceTimeNode nodes,
                        std::string& why_not) {
  const SpaceTimeNode lo = static_cast<SpaceTimeNode>(k) * nodes, hi = lo + 2 * nodes;
  for (std::size_t s = 0; s < own.simplices.size(); ++s)
    for (std::uint32_t g : own.simplices[s]) {
      const VertexKey* key = nullptr;
      if (g >= r.first_point) {
        key = &own.keys[g - r.first_point];
      } else if (before && g >= before->first_point) {
        key = &previous.keys[g - before->first_point];
        if (key->a < lo) key = nullptr;  // not on the shared step
      }
      if (!key || key->a < lo || key->b >= hi) {
        why_not = "simplex " + std::to_string(r.begin + s) + " (step pair " + std::to_string(k + 1) +
                  ") names point " + std::to_string(g) +
                  (key ? ", whose key is off the pair's steps" : " of an earlier pair");
        return false;
      }
    }
  return true;
}

}  // namespace

ExternalVolumeFileReport validate_external_volume4_file(SimplexMeshFileReader& in,
                                                        const std::string& file,
                                                        const TimeSeries& series, double alpha,
                                                        double beta,
                                                        const ExternalVolumeOptions& options) {
  check_arguments(series, alpha, beta, options.source);
  ExternalVolumeFileReport out;
  const std::size_t pairs = series.step_count() - 1;
  const auto nodes = static_cast<SpaceTimeNode>(node_count(series.grid()));
  const auto cells_per_step = static_cast<std::uint64_t>(cell_count(series.grid()));
  std::vector<PairRange> ranges;
  if (cells_per_step == 0) out.why_not = "the data's grid has no cells";
  else ranges = pair_ranges(in, cells_per_step, pairs, out.why_not);
  auto whole = [&] {
    out.streamed = false;
    out.report = validate_external_volume4(read_simplex_mesh(file), series, alpha, beta, options);
    return out;
  };
  if (ranges.empty()) return whole();

  const VolumeContext ctx = volume_context(series, 0, series.step_count() - 1, alpha, beta);
  ValidateOptions vo;
  vo.tetgen = false;
  StreamingConsistency stream(ctx, vo);  // no table: the exhaustive (check_facets) form
  VertexKeyChecker keys(series, alpha, beta, options.source);
  SimplexMesh4 previous, own;
  std::vector<double> previous_deviation;
  VolumeSums sums;
  double moved = 0;
  for (std::size_t k = 0; k < pairs; ++k) {
    const PairRange& r = ranges[k];
    in.read_points(r.first_point, r.points_end - r.first_point, own);
    in.read_simplices(r.begin, r.end - r.begin, own);
    if (!pair_is_streamable(own, previous, r, k ? &ranges[k - 1] : nullptr, k, nodes, out.why_not))
      return whole();
    // Keys first, as in the whole-volume check: they throw when the volume does not fit the data.
    std::vector<double> deviation = keys.add(own, r.first_point, r.begin);
    ExtractedPiece piece;
    piece.step = k;
    piece.first_point = r.first_point;
    piece.mesh = std::move(own);
    stream.add(piece);
    // The pair's volume (global simplex order, as volume_sums) and its share of the rounding bound.
    auto at = [&](std::uint32_t g) -> const std::array<double, 4>& {
      return g >= r.first_point ? piece.mesh.points[g - r.first_point]
                                : previous.points[g - ranges[k - 1].first_point];
    };
    double pair_deviation = 0;
    for (const auto& s : piece.mesh.simplices) {
      const double v = simplex_volume4(at(s[0]), at(s[1]), at(s[2]), at(s[3]), at(s[4]));
      sums.total += v;
      sums.abs_sum += std::abs(v);
      for (std::uint32_t g : s)
        pair_deviation = std::max(pair_deviation, g >= r.first_point ? deviation[g - r.first_point]
                                                                     : previous_deviation[g - ranges[k - 1].first_point]);
    }
    const Vec3 grid_origin = position_origin(series.grid());
    const bool rebased = piece.mesh.origin != MeshOrigin{grid_origin[0], grid_origin[1], grid_origin[2]};
    if (pair_deviation > 0 || rebased) {
      // The pair as a mesh of its own: its boundary bounds how far its volume moves.
      SimplexMesh4 local;
      local.origin = piece.mesh.origin;
      local.points = previous.points;
      local.points.insert(local.points.end(), piece.mesh.points.begin(), piece.mesh.points.end());
      const std::uint64_t base = k ? ranges[k - 1].first_point : r.first_point;
      for (const auto& s : piece.mesh.simplices)
        local.simplices.push_back({static_cast<std::uint32_t>(s[0] - base), static_cast<std::uint32_t>(s[1] - base),
                                   static_cast<std::uint32_t>(s[2] - base), static_cast<std::uint32_t>(s[3] - base),
                                   static_cast<std::uint32_t>(s[4] - base)});
      moved += 2.0 * pair_deviation * boundary_volume(local);
      if (rebased) moved += rebased_bound(local, series);  // each pair's boundary: an upper bound
    }
    out.largest_pair_simplices = std::max<std::uint64_t>(out.largest_pair_simplices, piece.mesh.simplices.size());
    previous = std::move(piece.mesh);
    previous_deviation = std::move(deviation);
  }
  ConsistencyReport stream_report = stream.finish();
  KeyChecks key_checks = keys.finish();
  ConsistencyReport& rep = out.report;
  rep.simplices = in.simplices();
  rep.vertices = in.points();
  rep.facets = stream_report.facets;
  rep.volumes = stream_report.volumes;
  for (const char* name : {"facets", "orientations"})
    if (const ConsistencyCheck* c = stream_report.find(name)) rep.checks.push_back(*c);
  rep.checks.push_back(std::move(key_checks.keys));
  rep.checks.push_back(std::move(key_checks.positions));
  add_volume_checks(rep, sums, in.simplices(), moved, series, alpha, beta, options);
  out.streamed = true;
  out.pairs = pairs;
  return out;
}

}  // namespace tviv
