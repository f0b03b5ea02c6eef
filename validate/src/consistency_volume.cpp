// Total volume against closed forms, and slices against the 3D table (consistency.hpp).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>

#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/slice.hpp"
#include "tviv/validate/consistency.hpp"

namespace tviv {

double halfspace_box_volume(const std::array<double, 4>& lo, const std::array<double, 4>& hi,
                            const std::array<double, 4>& g, double b) {
  double r = b;
  double fixed = 1.0;  // lengths of the axes the half-space does not depend on
  std::vector<double> a, len;
  for (int i = 0; i < 4; ++i) {
    const double L = hi[i] - lo[i];
    r -= g[i] * lo[i];
    if (g[i] == 0) {
      fixed *= L;
    } else if (g[i] > 0) {
      a.push_back(g[i]);
      len.push_back(L);
    } else {  // reflect the axis: g y = g L + |g| z
      r -= g[i] * L;
      a.push_back(-g[i]);
      len.push_back(L);
    }
  }
  const int m = static_cast<int>(a.size());
  if (m == 0) return r >= 0 ? fixed : 0.0;
  // vol{y in [0, L] : a . y <= r} = sum_S (-1)^|S| max(0, r - sum_S a_i L_i)^m / (m! prod a_i)
  double sum = 0.0, denominator = 1.0;
  for (int i = 0; i < m; ++i) denominator *= a[i] * double(i + 1);
  for (int mask = 0; mask < (1 << m); ++mask) {
    double shift = r;
    int bits = 0;
    for (int i = 0; i < m; ++i)
      if (mask >> i & 1) {
        shift -= a[i] * len[i];
        ++bits;
      }
    if (shift > 0) sum += (bits & 1 ? -1.0 : 1.0) * std::pow(shift, m);
  }
  return fixed * sum / denominator;
}

double linear_slab_volume(const std::array<double, 4>& lo, const std::array<double, 4>& hi,
                          const std::array<double, 4>& gradient, double offset, double alpha,
                          double beta) {
  return halfspace_box_volume(lo, hi, gradient, beta - offset) -
         halfspace_box_volume(lo, hi, gradient, alpha - offset);
}

ConsistencyCheck check_total_volume(const SimplexMesh4& mesh, double expected,
                                    double domain_volume, const std::string& what,
                                    double relative_tolerance) {
  ConsistencyCheck c;
  c.name = "volume";
  c.checked = mesh.simplices.size();
  const double total = total_volume4(mesh);
  const double error = std::abs(total - expected);
  // The tolerance is relative to the domain as well as to the expected value: a thin slab's
  // rounding scales with the simplices' size, not with the slab's small volume.
  const double tolerance = relative_tolerance * std::max(std::abs(expected), domain_volume);
  c.passed = error <= tolerance;
  c.failures = c.passed ? 0 : 1;
  c.worst_value = error;
  std::ostringstream d;
  d.precision(17);
  d << "total 4-volume " << total << " vs " << what << " " << expected << " (error " << error
    << ", tolerance " << tolerance << ")";
  c.detail = d.str();
  if (!c.passed) c.worst = "total 4-volume differs from " + what;
  return c;
}

namespace {

// A tetrahedron by its vertices' keys: sorted, with the parity of the sort (its orientation).
struct KeyedTet {
  std::array<VertexKey, 4> v;
  bool odd = false;
  friend auto operator<=>(const KeyedTet&, const KeyedTet&) = default;
  friend bool operator==(const KeyedTet&, const KeyedTet&) = default;
};

std::vector<KeyedTet> keyed_tets(const TetMesh3& mesh, const std::vector<VertexKey>& keys) {
  std::vector<KeyedTet> out;
  out.reserve(mesh.tets.size());
  for (const auto& t : mesh.tets) {
    KeyedTet k;
    for (int j = 0; j < 4; ++j) k.v[j] = keys[t[j]];
    for (int i = 1; i < 4; ++i)
      for (int j = i; j > 0 && k.v[j] < k.v[j - 1]; --j) {
        std::swap(k.v[j], k.v[j - 1]);
        k.odd = !k.odd;
      }
    out.push_back(k);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string key_text(const VertexKey& k) {
  if (k.is_node()) return "node " + std::to_string(k.a);
  return "edge (" + std::to_string(k.a) + ", " + std::to_string(k.b) + ") at " +
         (k.level ? "beta" : "alpha");
}

std::string tet_text(const KeyedTet& t) {
  std::string s = "{";
  for (int j = 0; j < 4; ++j) s += (j ? "; " : "") + key_text(t.v[j]);
  return s + (t.odd ? "} (odd order)" : "} (even order)");
}

}  // namespace

ConsistencyCheck check_slice_at_step(const SimplexMesh4& mesh, const TimeSeries& series,
                                     std::size_t k, const VolumeContext& ctx,
                                     const IntervalTable& table3) {
  ConsistencyCheck c;
  // Steps are numbered from 1 for people, in the series as opened (time_series.hpp); k is the
  // index in this (possibly sliced) series.
  const std::size_t step_number = series.step_number(k);
  c.name = "slice@step" + std::to_string(step_number);
  const double time = ctx.times.at(k);
  const std::string at_step = [&] {
    std::ostringstream os;
    os.precision(17);
    os << "step " << step_number << " (t = " << time << ")";
    return os.str();
  }();
  const std::uint64_t nodes = static_cast<std::uint64_t>(node_count(series.grid()));
  if (mesh.keys.size() != mesh.points.size() || nodes == 0) {
    c.skipped = true;
    c.detail = "the volume carries no vertex keys: its faces on a step cannot be named";
    return c;
  }
  // The 4D volume's 3-faces on step k, by keys, against the 3D table's tets there: the same
  // tetrahedra (the 4D table's facet at a step is the 3D table's entry), compared exactly as
  // sets of key tuples with orientation, and every shared vertex at the same position (bits).
  SliceStats st;
  std::vector<VertexKey> slice_keys, direct_keys;
  const TetMesh3 slice = slice_at_step(mesh, k, time, nodes, k == ctx.last_step, &st, &slice_keys);
  const std::uint64_t shift = static_cast<std::uint64_t>(k) * nodes;
  for (auto& key : slice_keys)  // to the 3D extraction's spatial keys (a vertex off the step stays unmatched)
    if (key.a >= shift && key.b >= shift && key.a / nodes == k && key.b / nodes == k) {
      key.a -= shift;
      key.b -= shift;
    }
  const std::vector<double> values = series.values(k);
  const TetMesh3 direct = extract_interval_volume_3d(series.grid(), values, ctx.alpha, ctx.beta,
                                                     table3, time, &direct_keys);
  const std::vector<KeyedTet> a = keyed_tets(slice, slice_keys), b = keyed_tets(direct, direct_keys);
  std::uint64_t extra = 0, missing = 0, moved = 0;
  std::string first;
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a[i] < b[j])) {
      if (extra++ == 0 && first.empty())
        first = "tet " + tet_text(a[i]) + " of the 4D volume's faces at " + at_step +
                " is not in the 3D table's interval volume";
      ++i;
    } else if (i == a.size() || b[j] < a[i]) {
      if (missing++ == 0 && first.empty())
        first = "tet " + tet_text(b[j]) + " of the 3D table's interval volume at " +
                at_step + " is missing from the 4D volume's faces there";
      ++j;
    } else {
      ++i, ++j;
    }
  }
  std::unordered_map<VertexKey, std::size_t, VertexKeyHash> position;
  for (std::size_t v = 0; v < direct_keys.size(); ++v) position.emplace(direct_keys[v], v);
  for (std::size_t v = 0; v < slice_keys.size(); ++v) {
    const auto it = position.find(slice_keys[v]);
    if (it == position.end() || slice.points[v] == direct.points[it->second]) continue;
    if (moved++ == 0 && first.empty())
      first = "vertex " + key_text(slice_keys[v]) + " is elsewhere in the 4D volume than in the 3D table";
  }
  c.checked = std::max(a.size(), b.size());
  c.failures = extra + missing + moved;
  c.passed = c.failures == 0;
  c.worst = first;
  // The geometric slice at t_k (slice_at_time, what `tviv extract --slice` writes), for the
  // record: it also takes the faces spanned by time-edge crossings at parameter 0 or 1, so on
  // plateau data it has more tets (flat or cancelling) with the same volume. Its volume is not
  // a pass criterion: the exact comparison above is stronger than any volume tolerance.
  SliceStats gs;
  const TetMesh3 geometric =
      slice_at_time(mesh, time, ctx.times.at(ctx.first_step), ctx.times.at(ctx.last_step), &gs);
  std::ostringstream d;
  d.precision(17);
  d << "faces at " << at_step << ": " << slice.tets.size()
    << " tets; 3D table: " << direct.tets.size() << " tets; " << extra << " extra, " << missing
    << " missing, " << moved << " vertices elsewhere; geometric slice: " << geometric.tets.size()
    << " tets, volume " << total_volume3(geometric) << " (3D table " << total_volume3(direct) << ")";
  c.detail = d.str();
  return c;
}

VolumeContext volume_context(const TimeSeries& series, std::size_t first_step,
                             std::size_t last_step, double alpha, double beta) {
  VolumeContext ctx;
  ctx.grid = series.grid_ptr();
  for (std::size_t k = 0; k < series.step_count(); ++k) ctx.times.push_back(series.time(k));
  ctx.first_step = first_step;
  ctx.last_step = last_step;
  ctx.alpha = alpha;
  ctx.beta = beta;
  ctx.handedness = grid_handedness(series.grid());
  return ctx;
}

}  // namespace tviv
