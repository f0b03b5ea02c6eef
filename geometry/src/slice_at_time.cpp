// Cutting the 4D interval volume by t = c (see slice.hpp).
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "tviv/core/error.hpp"
#include "tviv/geometry/slice.hpp"

namespace tviv {

namespace {

// Determinant of a small integer matrix by fraction-free (Bareiss) elimination; exact in int64
// for the entries 0..2 used here.
std::int64_t bareiss_det5(std::array<std::array<std::int64_t, 5>, 5> m) {
  int sign = 1;
  std::int64_t prev = 1;
  for (int k = 0; k < 4; ++k) {
    if (m[k][k] == 0) {
      int r = k + 1;
      while (r < 5 && m[r][k] == 0) ++r;
      if (r == 5) return 0;
      std::swap(m[k], m[r]);
      sign = -sign;
    }
    for (int i = k + 1; i < 5; ++i)
      for (int j = k + 1; j < 5; ++j) m[i][j] = (m[i][j] * m[k][k] - m[i][k] * m[k][j]) / prev;
    prev = m[k][k];
  }
  return sign * m[4][4];
}

// A cut point before resolution: the 4D edge (below vertex, above vertex), as simplex-local
// indices and mesh vertex indices.
struct CutPoint {
  int lb = 0, la = 0;           // local indices 0..4
  std::uint32_t gb = 0, ga = 0;  // mesh vertex indices
  std::uint64_t id() const {     // order used by the diagonal rule (injective, shared)
    const std::uint64_t lo = std::min(gb, ga), hi = std::max(gb, ga);
    return lo << 32 | hi;
  }
};

constexpr int kPrismPerm[6][6] = {{0, 1, 2, 3, 4, 5}, {1, 2, 0, 4, 5, 3}, {2, 0, 1, 5, 3, 4},
                                  {3, 4, 5, 0, 1, 2}, {4, 5, 3, 1, 2, 0}, {5, 3, 4, 2, 0, 1}};

// Which side of the cut a vertex is on, by its time coordinate (slice_at_time) or, at a time
// step, by its key (slice_at_step; `nodes` > 0).
struct CutRule {
  std::uint64_t nodes = 0;  // spatial node count: sides by keys when set
  std::uint64_t step = 0;
};

class Slicer {
 public:
  Slicer(const SimplexMesh4& mesh, double c, bool zero_above, SliceStats& stats, CutRule rule = {})
      : mesh_(mesh), c_(c), zero_above_(zero_above), stats_(stats), rule_(rule) {
    out_.origin = mesh.origin;
  }

  TetMesh3 run() {
    for (const auto& s : mesh_.simplices) cut(s);
    return std::move(out_);
  }

  // The mesh vertex each output vertex is (by keys only; lo != hi: a cut point).
  const std::vector<std::uint64_t>& origins() const { return origin_; }

 private:
  std::uint64_t first_step(std::uint32_t v) const {
    const VertexKey& k = mesh_.keys[v];
    return std::min(k.a, k.b) / rule_.nodes;
  }
  std::uint64_t last_step(std::uint32_t v) const {
    const VertexKey& k = mesh_.keys[v];
    return std::max(k.a, k.b) / rule_.nodes;
  }
  // A grid node of the step or a crossing on one of its spatial edges.
  bool on_step(std::uint32_t v) const {
    return first_step(v) == rule_.step && last_step(v) == rule_.step;
  }

  bool above(std::uint32_t v) const {
    if (rule_.nodes > 0)  // later than the step (a time edge out of it counts), or on it at the end
      return zero_above_ ? first_step(v) >= rule_.step : last_step(v) > rule_.step;
    const double t = mesh_.points[v][3];
    return zero_above_ ? t >= c_ : t > c_;
  }

  void cut(const std::array<std::uint32_t, 5>& s) {
    int below_local[5], above_local[5], nb = 0, na = 0;
    for (int i = 0; i < 5; ++i) (above(s[i]) ? above_local[na++] : below_local[nb++]) = i;
    if (nb == 0 || na == 0) return;
    ++stats_.simplices_cut;
    auto cp = [&](int lb, int la) { return CutPoint{lb, la, s[lb], s[la]}; };
    const int above_ref = above_local[0];
    if (nb == 1 || na == 1) {
      std::array<CutPoint, 4> q;
      for (int j = 0; j < 4; ++j)
        q[j] = nb == 1 ? cp(below_local[0], above_local[j]) : cp(below_local[j], above_local[0]);
      emit(q, above_ref);
      return;
    }
    std::array<CutPoint, 6> p;  // p[0..2] one triangle, p[3..5] the other, p[j]-p[j+3] edges
    for (int j = 0; j < 3; ++j) {
      if (nb == 2) {
        p[j] = cp(below_local[0], above_local[j]);
        p[j + 3] = cp(below_local[1], above_local[j]);
      } else {
        p[j] = cp(below_local[j], above_local[0]);
        p[j + 3] = cp(below_local[j], above_local[1]);
      }
    }
    int m = 0;
    for (int j = 1; j < 6; ++j)
      if (p[j].id() < p[m].id()) m = j;
    std::array<CutPoint, 6> q;
    for (int j = 0; j < 6; ++j) q[j] = p[kPrismPerm[m][j]];
    const bool diag15 = std::min(q[1].id(), q[5].id()) < std::min(q[2].id(), q[4].id());
    if (diag15) {
      emit({q[0], q[1], q[2], q[5]}, above_ref);
      emit({q[0], q[1], q[5], q[4]}, above_ref);
    } else {
      emit({q[0], q[1], q[2], q[4]}, above_ref);
      emit({q[0], q[4], q[2], q[5]}, above_ref);
    }
    emit({q[0], q[4], q[5], q[3]}, above_ref);
  }

  // The output vertex a cut point resolves to: the 4D vertex itself where it lies on the plane.
  std::uint64_t resolved(const CutPoint& p) const {
    if (rule_.nodes > 0) {
      if (on_step(p.gb)) return std::uint64_t{p.gb} << 32 | p.gb;
      if (on_step(p.ga)) return std::uint64_t{p.ga} << 32 | p.ga;
      return p.id();
    }
    const double tb = mesh_.points[p.gb][3], ta = mesh_.points[p.ga][3];
    if (tb == c_) return std::uint64_t{p.gb} << 32 | p.gb;
    if (ta == c_) return std::uint64_t{p.ga} << 32 | p.ga;
    return p.id();
  }

  std::uint32_t vertex(std::uint64_t rid) {
    auto [it, inserted] = index_.try_emplace(rid, static_cast<std::uint32_t>(out_.points.size()));
    if (!inserted) return it->second;
    origin_.push_back(rid);
    const auto lo = static_cast<std::uint32_t>(rid >> 32), hi = static_cast<std::uint32_t>(rid);
    const auto& a = mesh_.points[lo];
    const double fa = mesh_.values.empty() ? 0.0 : mesh_.values[lo];
    if (lo == hi) {
      out_.points.push_back({a[0], a[1], a[2]});
      out_.f.push_back(fa);
    } else {
      const auto& b = mesh_.points[hi];
      const double fb = mesh_.values.empty() ? 0.0 : mesh_.values[hi];
      const double s = (c_ - a[3]) / (b[3] - a[3]);
      std::array<double, 3> x;
      for (int k = 0; k < 3; ++k) x[k] = a[k] == b[k] ? a[k] : a[k] + s * (b[k] - a[k]);
      out_.points.push_back(x);
      out_.f.push_back(fa == fb ? fa : fa + s * (fb - fa));
    }
    out_.t.push_back(c_);
    return it->second;
  }

  void emit(const std::array<CutPoint, 4>& q, int above_ref) {
    std::array<std::uint64_t, 4> r;
    for (int j = 0; j < 4; ++j) r[j] = resolved(q[j]);
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        if (r[i] == r[j]) {
          ++stats_.degenerate_dropped;
          return;
        }
    // Barycentric rows scaled by 2 (the cut points at parameter 1/2, the above vertex): the sign
    // of this determinant relates the tetrahedron's 3D orientation to its 4-simplex's.
    std::array<std::array<std::int64_t, 5>, 5> m{};
    for (int j = 0; j < 4; ++j) {
      m[j][q[j].lb] += 1;
      m[j][q[j].la] += 1;
    }
    m[4][above_ref] = 2;
    const std::int64_t det = bareiss_det5(m);
    if (det == 0) {  // cannot happen for a cut of a simplex; counted rather than trusted
      ++stats_.degenerate_dropped;
      return;
    }
    std::array<std::uint32_t, 4> tet;
    for (int j = 0; j < 4; ++j) tet[j] = vertex(r[j]);
    if (det < 0) std::swap(tet[2], tet[3]);
    out_.tets.push_back(tet);
    ++stats_.tets;
  }

  const SimplexMesh4& mesh_;
  double c_;
  bool zero_above_;
  SliceStats& stats_;
  CutRule rule_;
  TetMesh3 out_;
  std::unordered_map<std::uint64_t, std::uint32_t> index_;
  std::vector<std::uint64_t> origin_;
};

}  // namespace

TetMesh3 slice_at_time(const SimplexMesh4& mesh, double c, double time_start, double time_end,
                       SliceStats* stats) {
  if (!std::isfinite(c) || c < time_start || c > time_end)
    throw InputError("", "--slice",
                     "slice time " + std::to_string(c) + " is outside the volume's time range [" +
                         std::to_string(time_start) + ", " + std::to_string(time_end) + "]");
  SliceStats st;
  TetMesh3 out = Slicer(mesh, c, c == time_end, st).run();
  if (stats) *stats = st;
  return out;
}

TetMesh3 slice_at_step(const SimplexMesh4& mesh, std::size_t step, double time,
                       std::uint64_t node_count, bool last, SliceStats* stats,
                       std::vector<VertexKey>* keys) {
  if (node_count == 0 || mesh.keys.size() != mesh.points.size())
    throw InputError("", "--slice", "a slice at a step needs the grid's node count and every vertex's key");
  SliceStats st;
  Slicer slicer(mesh, time, last, st, CutRule{node_count, step});
  TetMesh3 out = slicer.run();
  if (keys) {
    keys->clear();
    for (const std::uint64_t rid : slicer.origins()) {
      const auto lo = static_cast<std::uint32_t>(rid >> 32), hi = static_cast<std::uint32_t>(rid);
      // Every cut at a step resolves to a vertex on it (one end of each cut edge is on it).
      keys->push_back(lo == hi ? mesh.keys[lo] : VertexKey{~SpaceTimeNode{0}, ~SpaceTimeNode{0}, 255});
    }
  }
  if (stats) *stats = st;
  return out;
}

}  // namespace tviv
