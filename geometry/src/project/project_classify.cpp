// Exact classification of projected 4-simplices (see project.hpp), for three kernels.
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "tviv/core/error.hpp"
#include "tviv/geometry/orientation_predicates.hpp"
#include "project_emit.hpp"
#include "tviv/geometry/project.hpp"

namespace tviv {
namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using P3 = std::array<double, 3>;

// The five projected points with their coordinate along the direction (s) and their time (t).
struct Projected5 {
  std::array<P3, 5> u;
  std::array<double, 5> s;
  std::array<double, 5> t;
  // f at each point (the mesh's values), or NaN when the mesh has none.
  std::array<double, 5> f{kNoValue, kNoValue, kNoValue, kNoValue, kNoValue};
  static constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();
  bool has_values() const {
    for (double v : f)
      if (!std::isfinite(v)) return false;
    return true;
  }
};

// The four indices other than i, increasing.
constexpr std::array<std::array<int, 4>, 5> kOthers{{{1, 2, 3, 4}, {0, 2, 3, 4}, {0, 1, 3, 4},
                                                     {0, 1, 2, 4}, {0, 1, 2, 3}}};

// det[q-p, r-p, s-p] in double (the value CGAL's orientation takes the sign of).
inline double orient_value(const P3& p, const P3& q, const P3& r, const P3& s) {
  const double qx = q[0] - p[0], qy = q[1] - p[1], qz = q[2] - p[2];
  const double rx = r[0] - p[0], ry = r[1] - p[1], rz = r[2] - p[2];
  const double sx = s[0] - p[0], sy = s[1] - p[1], sz = s[2] - p[2];
  return qx * (ry * sz - rz * sy) - qy * (rx * sz - rz * sx) + qz * (rx * sy - ry * sx);
}

inline std::int8_t sign_of(double v) { return static_cast<std::int8_t>((v > 0) - (v < 0)); }

// The filtered kernel's determinant: orient3d_filtered (orientation_predicates.hpp), the static
// error-bound filter shared by every exact orientation in tviv, then orient3d_exact (CGAL).
using FilteredValue = FilteredDeterminant;
inline FilteredValue orient_filtered(const P3& p, const P3& q, const P3& r, const P3& s) {
  return orient3d_filtered(p, q, r, s);
}

// Two equal points among the four: the orientation is exactly zero.
inline bool has_repeated_point(const P3& p, const P3& q, const P3& r, const P3& s) {
  return p == q || p == r || p == s || q == r || q == s || r == s;
}

// Orientation sign of the four points with indices idx, for each kernel.
template <class Kernel>
struct Orient;

template <>
struct Orient<NaiveDoubleKernel> {
  explicit Orient(const Projected5& in) : in_(in) {}
  std::int8_t operator()(const std::array<int, 4>& i) const {
    return sign_of(orient_value(in_.u[i[0]], in_.u[i[1]], in_.u[i[2]], in_.u[i[3]]));
  }
  const Projected5& in_;
};

template <>
struct Orient<FilteredExactKernel> {
  explicit Orient(const Projected5& in) : in_(in) {}
  std::int8_t operator()(const std::array<int, 4>& i) const {
    const FilteredValue f = orient_filtered(in_.u[i[0]], in_.u[i[1]], in_.u[i[2]], in_.u[i[3]]);
    if (f.certain) return sign_of(f.value);
    if (has_repeated_point(in_.u[i[0]], in_.u[i[1]], in_.u[i[2]], in_.u[i[3]])) return 0;
    return static_cast<std::int8_t>(orient3d_exact(in_.u[i[0]], in_.u[i[1]], in_.u[i[2]], in_.u[i[3]]));
  }
  const Projected5& in_;
};

template <>
struct Orient<CgalFilteredKernel> {
  explicit Orient(const Projected5& in) : in_(in) {}
  std::int8_t operator()(const std::array<int, 4>& i) const {
    const auto pt = [&](int k) { return Epick::Point_3(in_.u[k][0], in_.u[k][1], in_.u[k][2]); };
    return static_cast<std::int8_t>(CGAL::orientation(pt(i[0]), pt(i[1]), pt(i[2]), pt(i[3])));
  }
  const Projected5& in_;
};

template <>
struct Orient<ExactConstructionsKernel> {
  explicit Orient(const Projected5& in) {
    for (int k = 0; k < 5; ++k) p_[k] = Epeck::Point_3(in.u[k][0], in.u[k][1], in.u[k][2]);
  }
  std::int8_t operator()(const std::array<int, 4>& i) const {
    return static_cast<std::int8_t>(CGAL::orientation(p_[i[0]], p_[i[1]], p_[i[2]], p_[i[3]]));
  }
  std::array<Epeck::Point_3, 5> p_;
};

// CGAL's filtered exact orientation (Epick) of four of the points.
inline std::int8_t cgal_orientation(const Projected5& in, const std::array<int, 4>& o) {
  auto pt = [&](int k) { return Epick::Point_3(in.u[k][0], in.u[k][1], in.u[k][2]); };
  return static_cast<std::int8_t>(CGAL::orientation(pt(o[0]), pt(o[1]), pt(o[2]), pt(o[3])));
}

// Weighted mean over one side of the partition, in double. Two points use a + mu (b - a), which
// keeps a coordinate the two share bit for bit.
inline double side_mean(const int* idx, int n, const double* w, const double* v) {
  if (n == 1) return v[idx[0]];
  if (n == 2) {
    const int a = idx[0], b = idx[1];
    if (v[a] == v[b]) return v[a];
    return v[a] + (w[b] / (w[a] + w[b])) * (v[b] - v[a]);
  }
  double sw = 0, swv = 0;
  for (int k = 0; k < n; ++k) {
    sw += w[idx[k]];
    swv += w[idx[k]] * v[idx[k]];
  }
  return swv / sw;
}

struct Sides {
  int pos[5], neg[5];
  int npos = 0, nneg = 0;
};

inline Sides sides_of(const std::array<std::int8_t, 5>& sign) {
  Sides s;
  for (int k = 0; k < 5; ++k) {
    if (sign[k] > 0) s.pos[s.npos++] = k;
    if (sign[k] < 0) s.neg[s.nneg++] = k;
  }
  return s;
}

// R, t_mid and dt from the exact signs and the double magnitudes |D_i| (w).
void construct_double(const Projected5& in, const double* w, SimplexProjection& out) {
  const Sides sd = sides_of(out.sign);
  const int* small = sd.npos <= sd.nneg ? sd.pos : sd.neg;
  const int nsmall = sd.npos <= sd.nneg ? sd.npos : sd.nneg;
  double coord[5];
  for (int c = 0; c < 3; ++c) {
    for (int k = 0; k < 5; ++k) coord[k] = in.u[k][c];
    out.radon_point[c] = side_mean(small, nsmall, w, coord);
  }
  const double s_pos = side_mean(sd.pos, sd.npos, w, in.s.data());
  const double s_neg = side_mean(sd.neg, sd.nneg, w, in.s.data());
  const double t_pos = side_mean(sd.pos, sd.npos, w, in.t.data());
  const double t_neg = side_mean(sd.neg, sd.nneg, w, in.t.data());
  out.dt = s_pos - s_neg;
  out.t_mid = 0.5 * (t_pos + t_neg);
  out.f_mid = 0.5 * (side_mean(sd.pos, sd.npos, w, in.f.data()) + side_mean(sd.neg, sd.nneg, w, in.f.data()));
}

// Exact constructions: lambda, R, s+, s-, t+, t- in exact arithmetic, rounded once.
void construct_exact(const Projected5& in, SimplexProjection& out) {
  using FT = Epeck::FT;
  std::array<std::array<FT, 3>, 5> u;
  for (int k = 0; k < 5; ++k)
    for (int c = 0; c < 3; ++c) u[k][c] = FT(in.u[k][c]);
  std::array<FT, 5> w;
  for (int i = 0; i < 5; ++i) {
    if (out.sign[i] == 0) {
      w[i] = FT(0);
      continue;
    }
    const auto& o = kOthers[static_cast<std::size_t>(i)];
    const auto& p = u[o[0]];
    FT m[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m[r][c] = u[o[r + 1]][c] - p[c];
    FT d = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    w[i] = CGAL::abs(d);
  }
  const Sides sd = sides_of(out.sign);
  auto mean = [&](const int* idx, int n, auto value) {
    FT sw(0), swv(0);
    for (int k = 0; k < n; ++k) {
      sw += w[idx[k]];
      swv += w[idx[k]] * value(idx[k]);
    }
    return FT(swv / sw);
  };
  for (int c = 0; c < 3; ++c)
    out.radon_point[c] =
        CGAL::to_double(mean(sd.pos, sd.npos, [&](int k) { return u[k][c]; }).exact());
  const FT s_pos = mean(sd.pos, sd.npos, [&](int k) { return FT(in.s[k]); });
  const FT s_neg = mean(sd.neg, sd.nneg, [&](int k) { return FT(in.s[k]); });
  const FT t_pos = mean(sd.pos, sd.npos, [&](int k) { return FT(in.t[k]); });
  const FT t_neg = mean(sd.neg, sd.nneg, [&](int k) { return FT(in.t[k]); });
  out.dt = CGAL::to_double(FT(s_pos - s_neg).exact());
  out.t_mid = CGAL::to_double(FT((t_pos + t_neg) / 2).exact());
  if (!in.has_values()) {
    out.f_mid = Projected5::kNoValue;
    return;
  }
  const FT f_pos = mean(sd.pos, sd.npos, [&](int k) { return FT(in.f[k]); });
  const FT f_neg = mean(sd.neg, sd.nneg, [&](int k) { return FT(in.f[k]); });
  out.f_mid = CGAL::to_double(FT((f_pos + f_neg) / 2).exact());
}

// Full classification: five orientations. The double kernels keep the determinant values as the
// weights of the constructions.
template <class Kernel>
void classify_full(const Projected5& in, SimplexProjection& out, PredicateStats* stats = nullptr) {
  out.from_shortcut = false;
  double value[5];
  if constexpr (std::is_same_v<Kernel, ExactConstructionsKernel>) {
    const Orient<Kernel> orient(in);
    for (int i = 0; i < 5; ++i) {
      const std::int8_t d = orient(kOthers[static_cast<std::size_t>(i)]);
      out.sign[i] = (i % 2) ? static_cast<std::int8_t>(-d) : d;
    }
    out.cls = projection_class_from_signs(out.sign);
    if (out.cls != ProjectionClass::flat) construct_exact(in, out);
    return;
  } else {
    for (int i = 0; i < 5; ++i) {
      const auto& o = kOthers[static_cast<std::size_t>(i)];
      std::int8_t d;
      if constexpr (std::is_same_v<Kernel, NaiveDoubleKernel>) {
        value[i] = orient_value(in.u[o[0]], in.u[o[1]], in.u[o[2]], in.u[o[3]]);
        d = sign_of(value[i]);
      } else if constexpr (std::is_same_v<Kernel, CgalFilteredKernel>) {
        value[i] = orient_value(in.u[o[0]], in.u[o[1]], in.u[o[2]], in.u[o[3]]);
        d = cgal_orientation(in, o);
      } else {
        const FilteredValue f = orient_filtered(in.u[o[0]], in.u[o[1]], in.u[o[2]], in.u[o[3]]);
        value[i] = f.value;
        if constexpr (kPredicateStats)
          if (stats) {
            ++stats->calls;
            stats->filter_failures += !f.certain;
          }
        if (f.certain)
          d = sign_of(f.value);
        else if (has_repeated_point(in.u[o[0]], in.u[o[1]], in.u[o[2]], in.u[o[3]]))
          d = 0;
        else
          d = static_cast<std::int8_t>(orient3d_exact(in.u[o[0]], in.u[o[1]], in.u[o[2]], in.u[o[3]]));
      }
      out.sign[i] = (i % 2) ? static_cast<std::int8_t>(-d) : d;
    }
  }
  out.cls = projection_class_from_signs(out.sign);
  if (out.cls == ProjectionClass::flat) return;
  double w[5];
  bool usable = true;
  for (int i = 0; i < 5; ++i) {
    w[i] = out.sign[i] == 0 ? 0.0 : std::abs(value[i]);
    // A weight whose exact sign is nonzero but whose double value underflowed to zero (or
    // overflowed) cannot be used; the exact construction takes over for this simplex.
    usable = usable && std::isfinite(w[i]) && (out.sign[i] == 0 || w[i] > 0);
  }
  if (!usable && !std::is_same_v<Kernel, NaiveDoubleKernel>) return construct_exact(in, out);
  construct_double(in, w, out);
}

// Class 5 from one coincident pair i < j: lambda_j = (-1)^j D_j and lambda_i = -lambda_j.
template <class Kernel>
void classify_coincident_pair(const Projected5& in, int i, int j, SimplexProjection& out) {
  const Orient<Kernel> orient(in);
  const std::int8_t d = orient(kOthers[static_cast<std::size_t>(j)]);
  out.sign = {0, 0, 0, 0, 0};
  out.from_shortcut = true;
  if (d == 0) {
    out.cls = ProjectionClass::flat;
    return;
  }
  out.sign[j] = (j % 2) ? static_cast<std::int8_t>(-d) : d;
  out.sign[i] = static_cast<std::int8_t>(-out.sign[j]);
  out.cls = ProjectionClass::c5;
  const int p = out.sign[i] > 0 ? i : j, n = out.sign[i] > 0 ? j : i;
  out.radon_point = in.u[i];
  out.dt = in.s[p] - in.s[n];
  out.t_mid = 0.5 * (in.t[p] + in.t[n]);
  out.f_mid = 0.5 * (in.f[p] + in.f[n]);
}

constexpr std::uint64_t kNoSpatialNode = std::numeric_limits<std::uint64_t>::max();

// The spatial node a vertex projects onto along t, from its key: a grid node, or a point on a
// time edge (n at step k, n at step k+1). Points on spatial edges give kNoSpatialNode.
std::uint64_t spatial_node_of(const VertexKey& key, std::uint64_t node_count) {
  if (key.is_node()) return key.a % node_count;
  if (key.b > key.a && key.b - key.a == node_count) return key.a % node_count;
  return kNoSpatialNode;
}

enum class ShortcutResult { not_applicable, rejected, decided };

// Tries the structural shortcut; returns decided with `out` filled, or says why not.
template <class Kernel>
ShortcutResult try_shortcut(const Projected5& in, const std::array<std::uint64_t, 5>& node,
                            SimplexProjection& out, int& orientation_calls) {
  int parent[5] = {0, 1, 2, 3, 4};
  int merges = 0, pair_i = -1, pair_j = -1;
  for (int i = 0; i < 5; ++i) {
    if (node[i] == kNoSpatialNode) continue;
    for (int j = i + 1; j < 5; ++j) {
      if (node[j] != node[i]) continue;
      // Same spatial node by the keys; the coordinates must agree bit for bit.
      if (in.u[i] != in.u[j]) return ShortcutResult::rejected;
      int a = i, b = j;
      while (parent[a] != a) a = parent[a];
      while (parent[b] != b) b = parent[b];
      if (a != b) {
        parent[b] = a;
        ++merges;
        pair_i = i;
        pair_j = j;
      }
    }
  }
  if (merges == 0) return ShortcutResult::not_applicable;
  if (merges >= 2) {  // at most three distinct points: coplanar
    out.sign = {0, 0, 0, 0, 0};
    out.cls = ProjectionClass::flat;
    out.from_shortcut = true;
    return ShortcutResult::decided;
  }
  ++orientation_calls;
  classify_coincident_pair<Kernel>(in, pair_i, pair_j, out);
  return ShortcutResult::decided;
}

Projected5 gather(const std::array<std::array<double, 4>, 5>& p, const ProjectionFrame& frame) {
  Projected5 in;
  for (int k = 0; k < 5; ++k) {
    in.u[k] = frame.project(p[k]);
    in.s[k] = frame.along(p[k]);
    in.t[k] = p[k][3];
  }
  return in;
}

using Clock = std::chrono::steady_clock;

}  // namespace

template <class Kernel>
SimplexProjection project_simplex(const std::array<std::array<double, 4>, 5>& p,
                                  const ProjectionFrame& frame) {
  SimplexProjection out;
  classify_full<Kernel>(gather(p, frame), out);
  return out;
}

namespace {

// Throws InputError on the first NaN/infinite coordinate or out-of-range index, in order. The
// scan is parallel; only a mesh that fails it is walked again in order to name the first fault.
void check_projection_input(const SimplexMesh4& mesh, bool parallel) {
  const std::size_t np = mesh.points.size(), ns = mesh.simplices.size();
  auto bad_point = [&](std::size_t i) {
    for (double c : mesh.points[i])
      if (!std::isfinite(c)) return true;
    return false;
  };
  auto bad_simplex = [&](std::size_t s) {
    for (auto v : mesh.simplices[s])
      if (v >= np) return true;
    return false;
  };
  auto any = [&](std::size_t n, auto bad) {
    if (!parallel) {
      for (std::size_t i = 0; i < n; ++i)
        if (bad(i)) return true;
      return false;
    }
    std::atomic<bool> found{false};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16384), [&](const auto& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i)
        if (bad(i)) {
          found = true;
          return;
        }
    });
    return found.load();
  };
  if (any(np, bad_point))
    for (std::size_t i = 0; i < np; ++i)
      if (bad_point(i))
        throw InputError("", "point " + std::to_string(i),
                         "4-simplex mesh has a NaN or infinite coordinate");
  if (any(ns, bad_simplex))
    for (std::size_t s = 0; s < ns; ++s)
      for (auto v : mesh.simplices[s])
        if (v >= np)
          throw InputError("", "simplex " + std::to_string(s),
                           "vertex index " + std::to_string(v) + " out of range");
}

// Classifies simplex by simplex (the same bits whatever the order or thread): the frame, the
// structural shortcut's spatial nodes and the values, set up once per mesh.
template <class Kernel>
class SimplexClassifier {
 public:
  SimplexClassifier(const SimplexMesh4& mesh, const ProjectOptions& options,
                    std::vector<std::uint64_t>& spatial)
      : mesh_(mesh), frame_(make_projection_frame(options.direction)) {
    const std::size_t np = mesh.points.size();
    shortcut_ = options.structural_shortcut && frame_.along_t() && options.spatial_node_count > 0 &&
                mesh.keys.size() == np && !std::is_same_v<Kernel, NaiveDoubleKernel>;
    with_values_ = mesh.values.size() == np;
    if (shortcut_) {
      spatial.resize(np);  // every element written below
      auto fill = [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i)
          spatial[i] = spatial_node_of(mesh.keys[i], options.spatial_node_count);
      };
      if (options.parallel)
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, np, 16384), fill);
      else
        fill(tbb::blocked_range<std::size_t>(0, np));
      spatial_ = spatial.data();
    }
  }
  const ProjectionFrame& frame() const { return frame_; }

  // Simplex s into `out` (overwritten whole); its counts into `tally`.
  void operator()(std::size_t s, SimplexProjection& out, ProjectionScratch::Block& tally) const {
    out = SimplexProjection{};
    const auto& simplex = mesh_.simplices[s];
    std::array<std::array<double, 4>, 5> p;
    for (int k = 0; k < 5; ++k) p[k] = mesh_.points[simplex[k]];
    Projected5 in = gather(p, frame_);
    if (with_values_)
      for (int k = 0; k < 5; ++k) in.f[k] = mesh_.values[simplex[k]];
    if (shortcut_) {
      std::array<std::uint64_t, 5> node;
      for (int k = 0; k < 5; ++k) node[k] = spatial_[simplex[k]];
      int c = 0;
      const ShortcutResult r = try_shortcut<Kernel>(in, node, out, c);
      tally.orientation_calls += static_cast<std::uint64_t>(c);
      if (r == ShortcutResult::decided) {
        ++tally.decided;
        ++tally.class_count[static_cast<int>(out.cls)];
        return;
      }
      if (r == ShortcutResult::rejected) ++tally.rejected;
    }
    classify_full<Kernel>(in, out, &tally.predicates);
    tally.orientation_calls += 5;
    ++tally.class_count[static_cast<int>(out.cls)];
  }

 private:
  const SimplexMesh4& mesh_;
  ProjectionFrame frame_;
  bool shortcut_ = false, with_values_ = false;
  const std::uint64_t* spatial_ = nullptr;
};

// Simplices per block: a block is classified (and emitted) by one task, its counts kept per
// block and summed in block order, so every output and count is the same at any thread count.
constexpr std::size_t kBlockSimplices = 4096;
// Blocks per run: the classes of one run (8 MB) are made, emitted, then overwritten by the next.
constexpr std::size_t kRunBlocks = 32;

void add_tally(ProjectStats& stats, const ProjectionScratch::Block& b) {
  for (int k = 0; k < kProjectionClassCount; ++k) stats.class_count[k] += b.class_count[k];
  stats.shortcut_decided += b.decided;
  stats.shortcut_rejected += b.rejected;
  stats.orientation_calls += b.orientation_calls;
  stats.predicates += b.predicates;
}

// Runs f(block) for blocks [0, n), in parallel or in order.
template <class F>
void for_blocks(std::size_t n, bool parallel, const F& f) {
  if (parallel)
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const auto& r) {
      for (std::size_t b = r.begin(); b != r.end(); ++b) f(b);
    });
  else
    for (std::size_t b = 0; b < n; ++b) f(b);
}

// v.size() >= n. New elements are value-initialised (only past the largest size so far: a
// reused vector is not touched again); a capacity shortfall reserves `estimate` (a first mesh
// grown run by run is then not copied run after run) and at least 1.5 times the capacity.
template <class T>
void ensure_size(std::vector<T>& v, std::size_t n, std::size_t estimate) {
  if (v.size() >= n) return;
  if (v.capacity() < n) v.reserve(std::max({n, estimate, v.capacity() + v.capacity() / 2}));
  v.resize(n);
}

}  // namespace

template <class Kernel>
std::vector<SimplexProjection> classify_simplices(const SimplexMesh4& mesh,
                                                  const ProjectOptions& options,
                                                  ProjectStats* stats) {
  const auto start = Clock::now();
  check_projection_input(mesh, options.parallel);
  std::vector<std::uint64_t> spatial;
  const SimplexClassifier<Kernel> classify(mesh, options, spatial);
  const std::size_t ns = mesh.simplices.size();
  std::vector<SimplexProjection> result(ns);
  std::vector<ProjectionScratch::Block> blocks((ns + kBlockSimplices - 1) / kBlockSimplices);
  for_blocks(blocks.size(), options.parallel, [&](std::size_t b) {
    const std::size_t end = std::min(ns, (b + 1) * kBlockSimplices);
    for (std::size_t s = b * kBlockSimplices; s < end; ++s) classify(s, result[s], blocks[b]);
  });
  if (stats) {
    const ProjectStats kept = *stats;
    *stats = ProjectStats{};
    stats->tets = kept.tets;
    stats->emit_seconds = kept.emit_seconds;
    stats->simplices = ns;
    for (const auto& b : blocks) add_tally(*stats, b);
    if constexpr (!kPredicateStats) stats->predicates = {};
    stats->classify_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  }
  return result;
}

template <class Kernel>
void project_simplices(const SimplexMesh4& mesh, const ProjectOptions& options, ThickTetMesh& out,
                       ProjectionScratch& scratch, ProjectStats* stats) {
  auto phase = Clock::now();
  double classify_seconds = 0, emit_seconds = 0;
  auto lap = [&](double& into) {
    const auto now = Clock::now();
    into += std::chrono::duration<double>(now - phase).count();
    phase = now;
  };
  check_projection_input(mesh, options.parallel);
  const SimplexClassifier<Kernel> classify(mesh, options, scratch.spatial_node);
  const ProjectionFrame& frame = classify.frame();
  const bool table1 = options.decomposition == Decomposition::table1;
  const std::size_t np = mesh.points.size(), ns = mesh.simplices.size();
  const bool with_values = mesh.values.size() == np;
  lap(classify_seconds);

  // The input points first (own t and f), then the R points in simplex order (decompose_simplices).
  // The projection is linear: relative positions project to positions relative to the
  // projected origin (the same origin for the projections along t).
  out.origin = frame.project({mesh.origin[0], mesh.origin[1], mesh.origin[2], 0.0});
  const std::size_t point_estimate = np + (table1 ? 0 : ns);
  ensure_size(out.points, np, point_estimate);
  ensure_size(out.t, np, point_estimate);
  ensure_size(out.dt, np, point_estimate);
  if (with_values) ensure_size(out.f, np, point_estimate);
  const project_detail::EmitTarget target{out, mesh, frame, table1, with_values,
                                          options.tet_provenance};
  auto points = [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) project_detail::emit_point(target, i);
  };
  if (options.parallel)
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, np, 8192), points);
  else
    points(tbb::blocked_range<std::size_t>(0, np));
  lap(emit_seconds);

  const auto& per_class = table1 ? project_detail::kTable1Tets : project_detail::kTable2Tets;
  const std::size_t run = kRunBlocks * kBlockSimplices;
  ensure_size(scratch.classes, std::min(ns, run), 0);
  if (stats) *stats = ProjectStats{};
  std::uint64_t tets = 0, r_points = 0;
  for (std::size_t first = 0; first < ns; first += run) {
    const std::size_t last = std::min(ns, first + run);
    const std::size_t nb = (last - first + kBlockSimplices - 1) / kBlockSimplices;
    scratch.blocks.assign(nb, ProjectionScratch::Block{});
    for_blocks(nb, options.parallel, [&](std::size_t b) {
      const std::size_t begin = first + b * kBlockSimplices;
      const std::size_t end = std::min(last, begin + kBlockSimplices);
      for (std::size_t s = begin; s < end; ++s)
        classify(s, scratch.classes[s - first], scratch.blocks[b]);
    });
    lap(classify_seconds);

    // Prefix sums over the blocks fix where each block's tetrahedra and R points go.
    for (auto& b : scratch.blocks) {
      b.tet_offset = tets;
      b.r_offset = r_points;
      for (int k = 0; k < kProjectionClassCount; ++k) {
        tets += b.class_count[k] * static_cast<std::uint64_t>(per_class[k]);
        if (!table1 && k != static_cast<int>(ProjectionClass::flat)) r_points += b.class_count[k];
      }
      if (stats) add_tally(*stats, b);
    }
    if (np + r_points > std::numeric_limits<std::uint32_t>::max())
      throw InputError("", "output", "more than 2^32 projected points");
    // Estimates for a first mesh: the rates so far over the whole mesh, a quarter over (reserved
    // capacity that is never written is never faulted in).
    const double scale = double(ns) / double(last) * 1.25;
    const auto tet_estimate = static_cast<std::size_t>(double(tets) * scale);
    const auto r_estimate = np + static_cast<std::size_t>(double(r_points) * scale);
    ensure_size(out.tets, tets, tet_estimate);
    if (options.tet_provenance) {
      ensure_size(out.tet_class, tets, tet_estimate);
      ensure_size(out.tet_source, tets, tet_estimate);
    }
    ensure_size(out.points, np + r_points, r_estimate);
    ensure_size(out.t, np + r_points, r_estimate);
    ensure_size(out.dt, np + r_points, r_estimate);
    if (with_values) ensure_size(out.f, np + r_points, r_estimate);
    for_blocks(nb, options.parallel, [&](std::size_t b) {
      const ProjectionScratch::Block& block = scratch.blocks[b];
      std::uint64_t tet = block.tet_offset, r = np + block.r_offset;
      const std::size_t begin = first + b * kBlockSimplices;
      const std::size_t end = std::min(last, begin + kBlockSimplices);
      for (std::size_t s = begin; s < end; ++s) {
        const SimplexProjection& pr = scratch.classes[s - first];
        if (pr.cls == ProjectionClass::flat) continue;
        tet += static_cast<std::uint64_t>(
            project_detail::emit_simplex_by_pattern(target, s, pr, tet, static_cast<std::uint32_t>(r)));
        r += table1 ? 0 : 1;
      }
    });
    lap(emit_seconds);
  }
  // Sized to this mesh (a shrink keeps the capacity; nothing is initialised).
  out.points.resize(np + r_points);
  out.t.resize(np + r_points);
  out.dt.resize(np + r_points);
  if (with_values) out.f.resize(np + r_points);
  else out.f.clear();
  out.tets.resize(tets);
  if (options.tet_provenance) {
    out.tet_class.resize(tets);
    out.tet_source.resize(tets);
  } else {
    out.tet_class.clear();
    out.tet_source.clear();
  }
  if (stats) {
    stats->simplices = ns;
    stats->tets = tets;
    if constexpr (!kPredicateStats) stats->predicates = {};
    stats->classify_seconds = classify_seconds;
    stats->emit_seconds = emit_seconds + std::chrono::duration<double>(Clock::now() - phase).count();
  }
}

template <class Kernel>
ThickTetMesh project_simplices(const SimplexMesh4& mesh, const ProjectOptions& options,
                               ProjectStats* stats) {
  ThickTetMesh out;
  ProjectionScratch scratch;
  project_simplices<Kernel>(mesh, options, out, scratch, stats);
  return out;
}

std::uint64_t count_classification_differences(const std::vector<SimplexProjection>& a,
                                               const std::vector<SimplexProjection>& b) {
  std::uint64_t n = a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
  const std::size_t m = a.size() < b.size() ? a.size() : b.size();
  for (std::size_t i = 0; i < m; ++i) n += (a[i].cls != b[i].cls || a[i].sign != b[i].sign);
  return n;
}

#define TVIV_INSTANTIATE_PROJECT(K)                                                          \
  template SimplexProjection project_simplex<K>(const std::array<std::array<double, 4>, 5>&, \
                                                const ProjectionFrame&);                     \
  template std::vector<SimplexProjection> classify_simplices<K>(                             \
      const SimplexMesh4&, const ProjectOptions&, ProjectStats*);                            \
  template void project_simplices<K>(const SimplexMesh4&, const ProjectOptions&, ThickTetMesh&, \
                                     ProjectionScratch&, ProjectStats*);                     \
  template ThickTetMesh project_simplices<K>(const SimplexMesh4&, const ProjectOptions&,      \
                                             ProjectStats*);
TVIV_INSTANTIATE_PROJECT(NaiveDoubleKernel)
TVIV_INSTANTIATE_PROJECT(FilteredExactKernel)
TVIV_INSTANTIATE_PROJECT(CgalFilteredKernel)
TVIV_INSTANTIATE_PROJECT(ExactConstructionsKernel)
#undef TVIV_INSTANTIATE_PROJECT

}  // namespace tviv
