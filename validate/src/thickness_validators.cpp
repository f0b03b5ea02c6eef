// Thickness validators (see thickness.hpp).
//
// Rounding model behind every bound: each coordinate the pipeline handles (the input, the
// projected points, the constructed R) may be off by a few units of rounding relative to its
// magnitude plus the simplex's extent, eps * (|x| + extent). To first order, a perturbation
// delta of vertex i changes a determinant by grad_i . delta, and a barycentric coordinate by
// |delta| * (face area) / (3 volume). The bounds are C * eps * (sum of these sensitivities) with
// C = 64: the computations chain fewer than ~30 rounded operations, so 64 covers them with
// margin, while any real error (a missing tetrahedron, a wrong dt, Table 1) is of the order of
// the quantity itself, far above the bound for any simplex not degenerate to rounding.

#include <CGAL/Exact_rational.h>
#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "tviv/geometry/orientation_predicates.hpp"
#include "tviv/validate/thickness.hpp"

namespace tviv {
namespace {

using P3 = std::array<double, 3>;
using P4 = std::array<double, 4>;

// Length of the longest edge between any two of the points (the scale of the rounding bounds).
template <class Points>  // an array of P3 or P4
double longest_edge(const Points& p) {
  double longest = 0;
  for (std::size_t a = 0; a < std::size(p); ++a)
    for (std::size_t b = a + 1; b < std::size(p); ++b) {
      double l2 = 0;
      for (std::size_t c = 0; c < p[a].size(); ++c) l2 += (p[a][c] - p[b][c]) * (p[a][c] - p[b][c]);
      longest = std::max(longest, std::sqrt(l2));
    }
  return longest;
}
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kSafety = 64.0;

double det3(const double m[3][3]) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

// 4x4 determinant and its cofactor matrix (cof[r][c] = d det / d m[r][c]).
double det4_with_cofactors(const double m[4][4], double cof[4][4]) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      double a[3][3];
      for (int rr = 0, i = 0; rr < 4; ++rr) {
        if (rr == r) continue;
        for (int cc = 0, j = 0; cc < 4; ++cc)
          if (cc != c) a[i][j++] = m[rr][cc];
        ++i;
      }
      cof[r][c] = ((r + c) % 2 ? -1.0 : 1.0) * det3(a);
    }
  double d = 0;
  for (int c = 0; c < 4; ++c) d += m[0][c] * cof[0][c];
  return d;
}

double simplex_magnitude(const SimplexMesh4& mesh, std::uint32_t s) {
  double mag = 0;
  if (s >= mesh.simplices.size()) return INFINITY;
  for (auto v : mesh.simplices[s])
    for (double c : mesh.points[v]) mag = std::max(mag, std::abs(c));
  return mag;
}

// The permanent of a nonnegative 4x4 matrix (as det4_with_cofactors, without signs).
double permanent4(const double m[4][4], double cof[4][4]) {
  double total = 0;
  for (int c = 0; c < 4; ++c) {
    double a[3][3];
    for (int rr = 1, i = 0; rr < 4; ++rr, ++i)
      for (int cc = 0, j = 0; cc < 4; ++cc)
        if (cc != c) a[i][j++] = m[rr][cc];
    cof[0][c] = a[0][0] * (a[1][1] * a[2][2] + a[1][2] * a[2][1]) +
                a[0][1] * (a[1][0] * a[2][2] + a[1][2] * a[2][0]) +
                a[0][2] * (a[1][0] * a[2][1] + a[1][1] * a[2][0]);
    total += m[0][c] * cof[0][c];
  }
  return total;
}

double signed_volume3(const P3& a, const P3& b, const P3& c, const P3& d) {
  const double m[3][3] = {{b[0] - a[0], b[1] - a[1], b[2] - a[2]},
                          {c[0] - a[0], c[1] - a[1], c[2] - a[2]},
                          {d[0] - a[0], d[1] - a[1], d[2] - a[2]}};
  return det3(m) / 6.0;
}

void note(ThicknessReport& r, std::uint64_t index, double error, double bound, double expected,
          const std::string& detail_if_worst) {
  ++r.checked;
  const double ratio = std::isnan(error) || std::isnan(bound) ? INFINITY
                       : bound > 0                          ? error / bound
                                                            : (error > 0 ? INFINITY : 0.0);
  if (!(ratio <= 1.0)) ++r.failures;  // NaN counts as a failure
  if (expected != 0 && std::isfinite(error))
    r.max_relative_error = std::max(r.max_relative_error, error / std::abs(expected));
  if (ratio > r.worst_ratio || (std::isnan(ratio) && !std::isnan(r.worst_ratio))) {
    r.worst_ratio = ratio;
    r.worst_value = error;
    r.worst_index = static_cast<std::int64_t>(index);
    r.worst = detail_if_worst;
  }
}

void finish(ThicknessReport& r) { r.passed = r.failures == 0; }

// A tetrahedron of the output, ready for point location and interpolation.
struct TetGeom {
  std::array<P3, 4> p;
  std::array<double, 4> dt;
  double volume = 0;       // signed
  double sensitivity = 0;  // bound on |d interpolated dt| per unit of relative rounding
};

// `source_magnitude`: the largest coordinate of the tet's source 4-simplex; dt at R is a
// difference of means of such coordinates, so it carries an absolute rounding error of that size.
TetGeom tet_geom(const ThickTetMesh& m, std::size_t k, double source_magnitude) {
  TetGeom g;
  double mag = 0, longest = 0, dtmax = 0;
  for (int j = 0; j < 4; ++j) {
    g.p[j] = m.points[m.tets[k][j]];
    g.dt[j] = m.dt[m.tets[k][j]];
    dtmax = std::max(dtmax, std::abs(g.dt[j]));
    for (double c : g.p[j]) mag = std::max(mag, std::abs(c));
  }
  longest = longest_edge(g.p);
  g.volume = signed_volume3(g.p[0], g.p[1], g.p[2], g.p[3]);
  // A point moved by eps (mag + longest) changes a barycentric coordinate by at most that times
  // (largest face area <= longest^2 / 2) / (3 |volume|).
  g.sensitivity = g.volume != 0 ? dtmax * (mag + longest) * longest * longest / (6 * std::abs(g.volume))
                                : INFINITY;
  g.sensitivity += source_magnitude;
  return g;
}

// Interpolated dt of `g` at q when q lies in the closed tetrahedron (exact orientation tests
// against the tet's own orientation); false outside.
bool interpolate(const TetGeom& g, const P3& q, double& value) {
  const auto &a = g.p[0], &b = g.p[1], &c = g.p[2], &d = g.p[3];
  const int o = orient3d(a, b, c, d);
  if (o == 0) return false;
  const std::array<int, 4> s{orient3d(q, b, c, d), orient3d(a, q, c, d), orient3d(a, b, q, d),
                             orient3d(a, b, c, q)};
  for (auto si : s)
    if (si == -o) return false;
  const double w[4] = {signed_volume3(q, g.p[1], g.p[2], g.p[3]),
                       signed_volume3(g.p[0], q, g.p[2], g.p[3]),
                       signed_volume3(g.p[0], g.p[1], q, g.p[3]),
                       signed_volume3(g.p[0], g.p[1], g.p[2], q)};
  value = (w[0] * g.dt[0] + w[1] * g.dt[1] + w[2] * g.dt[2] + w[3] * g.dt[3]) / g.volume;
  return true;
}

// A random point of the tetrahedron (uniform), from sorted uniforms.
P3 random_point(const TetGeom& g, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double e[3] = {u(rng), u(rng), u(rng)};
  std::sort(e, e + 3);
  const double w[4] = {e[0], e[1] - e[0], e[2] - e[1], 1.0 - e[2]};
  P3 q{0, 0, 0};
  for (int j = 0; j < 4; ++j)
    for (int c = 0; c < 3; ++c) q[c] += w[j] * g.p[j][c];
  return q;
}

// Index of a tet chosen with probability proportional to |volume|.
class VolumeSampler {
 public:
  explicit VolumeSampler(const std::vector<double>& volumes) {
    cumulative_.reserve(volumes.size());
    double sum = 0;
    for (double v : volumes) cumulative_.push_back(sum += std::abs(v));
  }
  bool empty() const { return cumulative_.empty() || !(cumulative_.back() > 0); }
  std::size_t operator()(std::mt19937_64& rng) const {
    std::uniform_real_distribution<double> u(0.0, cumulative_.back());
    const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), u(rng));
    return std::min<std::size_t>(static_cast<std::size_t>(it - cumulative_.begin()),
                                 cumulative_.size() - 1);
  }

 private:
  std::vector<double> cumulative_;
};

// Uniform bins over sample points, to find the samples inside a box.
class SampleBins {
 public:
  explicit SampleBins(const std::vector<P3>& pts) : pts_(pts) {
    lo_ = hi_ = pts.empty() ? P3{0, 0, 0} : pts[0];
    for (const auto& p : pts)
      for (int c = 0; c < 3; ++c) lo_[c] = std::min(lo_[c], p[c]), hi_[c] = std::max(hi_[c], p[c]);
    n_ = std::max(1, static_cast<int>(std::cbrt(static_cast<double>(pts.size()) / 2.0)));
    bins_.resize(static_cast<std::size_t>(n_) * n_ * n_);
    for (std::size_t i = 0; i < pts.size(); ++i) bins_[bin_of(pts[i])].push_back(i);
  }
  template <class F>
  void for_each_in_box(const P3& lo, const P3& hi, F&& f) const {
    std::array<int, 3> a, b;
    for (int c = 0; c < 3; ++c) {
      if (hi[c] < lo_[c] || lo[c] > hi_[c]) return;
      a[c] = cell(lo[c], c);
      b[c] = cell(hi[c], c);
    }
    for (int z = a[2]; z <= b[2]; ++z)
      for (int y = a[1]; y <= b[1]; ++y)
        for (int x = a[0]; x <= b[0]; ++x)
          for (std::size_t i : bins_[static_cast<std::size_t>(x + n_ * (y + n_ * z))]) {
            const P3& p = pts_[i];
            if (p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1] &&
                p[2] >= lo[2] && p[2] <= hi[2])
              f(i);
          }
  }

 private:
  int cell(double v, int c) const {
    const double w = hi_[c] - lo_[c];
    if (!(w > 0)) return 0;
    const int k = static_cast<int>((v - lo_[c]) / w * n_);
    return std::clamp(k, 0, n_ - 1);
  }
  std::size_t bin_of(const P3& p) const {
    return static_cast<std::size_t>(cell(p[0], 0) + n_ * (cell(p[1], 1) + n_ * cell(p[2], 2)));
  }
  const std::vector<P3>& pts_;
  P3 lo_, hi_;
  int n_ = 1;
  std::vector<std::vector<std::size_t>> bins_;
};

// The line x(l) = sum_j q_j b_j + l d clipped against a 4-simplex v (m = v[1..4] - v[0], with
// determinant det != 0 and cofactors cof), by its 4D barycentric coordinates
// beta_i(l) = a_i + l c_i >= 0. `length` is signed like det; `slack` is the rounding scale of the
// solve (infinite for a simplex of volume below rounding); `meets` allows for that rounding.
// `position_gradient` bounds |d length / d q| through the two constraints that end the fibre.
struct FibreClip {
  double length = 0, lmin = 0, lmax = 0, slack = INFINITY, position_gradient = INFINITY;
  bool meets = false;
};

FibreClip clip_fibre(const P4 v[5], const double cof[4][4], double det, double mag,
                     double longest, const P3& q, const ProjectionFrame& frame) {
  FibreClip out;
  P4 x0;
  for (int c = 0; c < 4; ++c)
    x0[c] = q[0] * frame.basis[0][c] + q[1] * frame.basis[1][c] + q[2] * frame.basis[2][c] - v[0][c];
  // Solve m^T beta' = x0 and m^T gamma' = d with the adjugate: beta'_r = sum_c cof[r][c] x_c / det.
  double a[5], cc[5], grad[5][3] = {};
  double sa = 0, sc = 0;
  for (int row = 0; row < 4; ++row) {
    double ax = 0, dx = 0;
    for (int c = 0; c < 4; ++c) ax += cof[row][c] * x0[c], dx += cof[row][c] * frame.direction[c];
    for (int j = 0; j < 3; ++j) {
      for (int c = 0; c < 4; ++c) grad[row + 1][j] += cof[row][c] * frame.basis[j][c] / det;
      grad[0][j] -= grad[row + 1][j];
    }
    a[row + 1] = ax / det;
    cc[row + 1] = dx / det;
    sa += a[row + 1];
    sc += cc[row + 1];
  }
  a[0] = 1.0 - sa;
  cc[0] = -sc;
  double lmin = -INFINITY, lmax = INFINITY;
  int kmin = -1, kmax = -1;
  for (int k = 0; k < 5; ++k) {
    if (cc[k] > 0) {
      if (-a[k] / cc[k] > lmin) lmin = -a[k] / cc[k], kmin = k;
    } else if (cc[k] < 0) {
      if (-a[k] / cc[k] < lmax) lmax = -a[k] / cc[k], kmax = k;
    } else if (a[k] < 0) {
      lmax = -INFINITY;
    }
  }
  // Relative error of the solve ~ eps * condition (longest^4 / |det|) over a length <= longest.
  const double cond = longest * longest * longest * (mag + longest) / std::abs(det);
  out.slack = longest * cond;
  out.lmin = lmin;
  out.lmax = lmax;
  // A 4-simplex of volume below rounding cannot be clipped; its fibres are of rounding length
  // except over a shadow of rounding thickness, which random samples miss.
  out.meets = std::isfinite(out.slack) && lmax > lmin - kSafety * kEps * out.slack;
  const double length = lmax > lmin ? lmax - lmin : 0.0;
  out.length = det > 0 ? length : -length;
  auto norm = [&](int k) {
    return std::sqrt(grad[k][0] * grad[k][0] + grad[k][1] * grad[k][1] + grad[k][2] * grad[k][2]) /
           std::abs(cc[k]);
  };
  out.position_gradient = kmin >= 0 && kmax >= 0 ? norm(kmin) + norm(kmax) : INFINITY;
  return out;
}

// ---- The thick vertex of classes 3(a), 3(b), 4 and 5, decided in exact arithmetic ----
//
// Why R is the Radon point and dt its fibre's length (the statement the check rests on). A
// point of the 4-simplex is sum mu_k V_k (mu >= 0, sum mu_k = 1). Over a point x of the shadow
// the fibre is mu0 + l lambda, with lambda the affine dependence of the projected points
// (sum lambda_k = 0, sum lambda_k P_k = 0; lambda_i = (-1)^i D_i as in project.hpp), along which
// s changes by l sum lambda_k s_k. The fibre's l-range has length
//   min_{lambda_k > 0} mu0_k / lambda_k + min_{lambda_k < 0} mu0_k / |lambda_k|
//   <= (sum_{lambda_k > 0} mu0_k + sum_{lambda_k < 0} mu0_k) / S <= 1 / S,  S = sum_{+} lambda_k,
// with equality only for mu0 running from lambda+ / S to |lambda-| / S: the fibre over the Radon
// point R* = sum_{+} lambda_k P_k / S is the unique longest, of signed length
// dt* = sum_k lambda_k s_k / S = s+ - s-. So R* is the point of the shadow where the fibre is
// longest (Table 2's P4 in classes 4 and 5, P5 in 3(b), P6 in 3(a)) and dt* its length. Both
// are rational in the doubles, so they are computed exactly (an interval first, CGAL's exact
// rationals when the interval cannot decide) and the emitted R and dt are judged against them:
//   - R: in classes 3(b), 4 and 5 the Radon point is a vertex (the one on the lone side), which
//     project.hpp constructs without arithmetic: R must be that vertex's point bit for bit. In
//     3(a) it is the crossing of two segments, constructed in double: R must lie within the
//     construction's rounding bound (rounding_of_mean) of R*, per coordinate.
//   - dt: within the rounding bound of the double means (rounding_of_mean) of dt*.
// Only the comparison with a bound involves the doubles' rounding; the class, the point R* and
// dt* are exact.

// The four indices other than i, increasing (project.hpp's D_i).
constexpr std::array<std::array<int, 4>, 5> kOthers{{{1, 2, 3, 4}, {0, 2, 3, 4}, {0, 1, 3, 4},
                                                     {0, 1, 2, 4}, {0, 1, 2, 3}}};

// The five projected points of a simplex, their coordinate along the direction and the exact
// signs of lambda.
struct Projected5 {
  std::array<P3, 5> u;
  std::array<double, 5> s;
  std::array<std::int8_t, 5> sign;
};

Projected5 project5(const P4 v[5], const ProjectionFrame& frame) {
  Projected5 in;
  for (int k = 0; k < 5; ++k) in.u[k] = frame.project(v[k]), in.s[k] = frame.along(v[k]);
  for (int i = 0; i < 5; ++i) {
    const auto& o = kOthers[static_cast<std::size_t>(i)];
    const int d = orient3d(in.u[o[0]], in.u[o[1]], in.u[o[2]], in.u[o[3]]);
    in.sign[i] = static_cast<std::int8_t>((i % 2) ? -d : d);
  }
  return in;
}

template <class NT>
struct RadonValues {
  std::array<NT, 3> r;
  NT dt;
};

// R* and dt* (above) in NT, from the doubles and the exact signs.
template <class NT>
RadonValues<NT> radon_values(const Projected5& in) {
  std::array<NT, 5> lambda;
  NT total(0);
  for (int i = 0; i < 5; ++i) {
    lambda[i] = NT(0);
    if (in.sign[i] == 0) continue;
    const auto& o = kOthers[static_cast<std::size_t>(i)];
    NT m[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m[r][c] = NT(in.u[o[r + 1]][c]) - NT(in.u[o[0]][c]);
    const NT d = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                 m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                 m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    lambda[i] = (i % 2) ? NT(-d) : d;
    if (in.sign[i] > 0) total += lambda[i];
  }
  RadonValues<NT> out;
  for (int c = 0; c < 3; ++c) {
    NT sum(0);
    for (int i = 0; i < 5; ++i)
      if (in.sign[i] > 0) sum += lambda[i] * NT(in.u[i][c]);
    out.r[c] = sum / total;
  }
  NT ds(0);
  for (int i = 0; i < 5; ++i)
    if (in.sign[i] != 0) ds += lambda[i] * NT(in.s[i]);
  out.dt = ds / total;
  return out;
}

// The exact verdict on one emitted R and dt against R* and dt*, with the bounds given.
struct RadonVerdict {
  bool position_ok = true, dt_ok = true;
  double position_error = 0, dt_error = 0;  // |R - R*| (worst coordinate), |dt - dt*|
  int position_axis = -1;                   // the coordinate that failed
  double exact_dt = 0;
};

template <class NT>
RadonVerdict judge_radon(const Projected5& in, const P3& r, double dt, bool position,
                         const P3& position_bound, double dt_bound) {
  const RadonValues<NT> v = radon_values<NT>(in);
  RadonVerdict out;
  const NT dt_error = CGAL::abs(NT(dt) - v.dt);
  out.dt_ok = dt_error <= NT(dt_bound);  // an uncertain interval throws: the exact type decides
  out.dt_error = CGAL::to_double(dt_error);
  out.exact_dt = CGAL::to_double(v.dt);
  if (position)
    for (int c = 0; c < 3; ++c) {
      const NT e = CGAL::abs(NT(r[c]) - v.r[c]);
      const bool ok = e <= NT(position_bound[c]);
      const double ed = CGAL::to_double(e);
      if (!ok && out.position_ok) out.position_axis = c;
      out.position_ok = out.position_ok && ok;
      out.position_error = std::max(out.position_error, ed);
    }
  return out;
}

RadonVerdict judge_radon_exactly(const Projected5& in, const P3& r, double dt, bool position,
                                 const P3& position_bound, double dt_bound) {
  {
    CGAL::Protect_FPU_rounding<true> upward;  // CGAL's interval arithmetic rounds upwards
    try {
      return judge_radon<CGAL::Interval_nt_advanced>(in, r, dt, position, position_bound, dt_bound);
    } catch (CGAL::Uncertain_conversion_exception&) {
    }
  }
  return judge_radon<CGAL::Exact_rational>(in, r, dt, position, position_bound, dt_bound);
}

// The rounding of project.hpp's double construction of a weighted mean over one side, as a
// bound per unit of the values' spread. The weights |D_k| are double determinants of the
// differences from the first of their four points, each off by at most 9 u P_k (P_k their
// permanent; orientation_predicates.hpp's filter bound, taken as kSafety u P_k here); the mean
// sum w_k x_k / sum w_k then moves by at most (sum of the weights' errors) / (the smallest
// possible sum of weights) times the spread of x over the side. Returns infinity when the
// weights' errors reach their sum (weights below rounding: not checkable).
struct SideRounding {
  double per_spread = 0;  // the mean's error per unit spread of the averaged values
  int n = 0;              // points on the side
  int idx[4] = {0, 0, 0, 0};
};

SideRounding rounding_of_mean(const Projected5& in, int side) {
  SideRounding out;
  double weight = 0, error = 0;
  for (int i = 0; i < 5; ++i) {
    if (in.sign[i] != side) continue;
    if (out.n < 4) out.idx[out.n] = i;
    ++out.n;
    const auto& o = kOthers[static_cast<std::size_t>(i)];
    double m[3][3], a[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        m[r][c] = in.u[o[r + 1]][c] - in.u[o[0]][c], a[r][c] = std::abs(m[r][c]);
    const double permanent = a[0][0] * (a[1][1] * a[2][2] + a[1][2] * a[2][1]) +
                             a[0][1] * (a[1][0] * a[2][2] + a[1][2] * a[2][0]) +
                             a[0][2] * (a[1][0] * a[2][1] + a[1][1] * a[2][0]);
    weight += std::abs(det3(m));
    error += kSafety * kEps * permanent;
  }
  if (out.n <= 1) return out;  // one point: its value, no arithmetic
  const double least = weight - 2 * error;  // below the exact sum of weights
  out.per_spread = least > 0 ? error / least : INFINITY;
  return out;
}

// Spread (max - min) of a value over a side's points.
template <class Value>
double spread(const SideRounding& side, Value&& value) {
  double lo = INFINITY, hi = -INFINITY;
  for (int k = 0; k < side.n && k < 4; ++k)
    lo = std::min(lo, value(side.idx[k])), hi = std::max(hi, value(side.idx[k]));
  return side.n > 1 ? hi - lo : 0.0;
}

std::string point_text(const P3& p) {
  std::ostringstream os;
  os.precision(17);
  os << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return os.str();
}

}  // namespace

ThicknessReport check_simplex_volumes(const SimplexMesh4& mesh, const ThickTetMesh& tets,
                                      const ProjectionFrame& frame) {
  ThicknessReport r;
  r.name = "simplex-volume";
  r.worst_kind = "simplex";
  const std::size_t ns = mesh.simplices.size();
  std::vector<double> integral(ns, 0.0), slack(ns, 0.0);
  std::vector<std::uint32_t> count(ns, 0);
  for (std::size_t k = 0; k < tets.tets.size(); ++k) {
    const std::uint32_t s = tets.tet_source[k];
    if (s >= ns) {
      ++r.failures;
      r.worst = "tet " + std::to_string(k) + " names simplex " + std::to_string(s);
      continue;
    }
    const auto& t = tets.tets[k];
    const double v = signed_volume3(tets.points[t[0]], tets.points[t[1]], tets.points[t[2]],
                                    tets.points[t[3]]);
    const double mean = (tets.dt[t[0]] + tets.dt[t[1]] + tets.dt[t[2]] + tets.dt[t[3]]) / 4.0;
    integral[s] += v * mean;
    slack[s] += std::abs(v * mean);
    ++count[s];
  }
  for (std::size_t s = 0; s < ns; ++s) {
    P4 p[5];
    for (int k = 0; k < 5; ++k) p[k] = mesh.points[mesh.simplices[s][k]];
    double m[4][4], cof[4][4];
    P4 extent{0, 0, 0, 0};
    for (int row = 0; row < 4; ++row)
      for (int c = 0; c < 4; ++c) {
        m[row][c] = p[row + 1][c] - p[0][c];
        extent[c] = std::max(extent[c], std::abs(m[row][c]));
      }
    const double volume = det4_with_cofactors(m, cof) / 24.0;
    // First-order sensitivity of the determinant to each vertex (vertex 0: minus the sum).
    double bound = 0;
    const double ext_norm = std::sqrt(extent[0] * extent[0] + extent[1] * extent[1] +
                                      extent[2] * extent[2] + extent[3] * extent[3]);
    for (int i = 0; i < 5; ++i) {
      double g[4];
      for (int c = 0; c < 4; ++c) {
        g[c] = 0;
        if (i == 0)
          for (int row = 0; row < 4; ++row) g[c] -= cof[row][c];
        else
          g[c] = cof[i - 1][c];
      }
      if (frame.axis >= 0) {  // coordinates are not mixed: per-axis rounding
        for (int c = 0; c < 4; ++c) bound += std::abs(g[c]) * (std::abs(p[i][c]) + extent[c]);
      } else {  // a rotated frame mixes all coordinates into each projected one
        double norm = 0, gn = 0;
        for (int c = 0; c < 4; ++c) norm += p[i][c] * p[i][c], gn += g[c] * g[c];
        bound += std::sqrt(gn) * (std::sqrt(norm) + ext_norm);
      }
    }
    // Plus the rounding of evaluating the determinant itself, which first-order sensitivity
    // misses where the cofactors vanish (a simplex flat in two directions): eps times the
    // permanent of |m|, the sum of the absolute values of the 24 products.
    double abs_m[4][4], abs_cof[4][4];
    for (int row = 0; row < 4; ++row)
      for (int c = 0; c < 4; ++c) abs_m[row][c] = std::abs(m[row][c]);
    const double permanent = permanent4(abs_m, abs_cof);
    bound = kSafety * kEps * ((bound + permanent) / 24.0 + slack[s]);
    const double error = std::abs(integral[s] - volume);
    std::string detail;
    if (error > r.worst_ratio * bound) {
      std::ostringstream os;
      os.precision(17);
      os << "simplex " << s << " (" << count[s] << " tets)"
         << "): sum of volume x mean dt = " << integral[s] << ", 4-volume = " << volume
         << ", bound " << bound;
      detail = os.str();
    }
    note(r, s, error, bound, volume, detail);
  }
  finish(r);
  return r;
}

ThicknessReport check_fibre_identity(const SimplexMesh4& mesh, const ThickTetMesh& tets,
                                     const ProjectionFrame& frame, int samples,
                                     std::uint64_t seed) {
  ThicknessReport r;
  r.name = "fibre";
  r.worst_kind = "sample";
  std::vector<TetGeom> geom(tets.tets.size());
  std::vector<double> volumes(tets.tets.size());
  for (std::size_t k = 0; k < tets.tets.size(); ++k) {
    geom[k] = tet_geom(tets, k, simplex_magnitude(mesh, tets.tet_source[k]));
    volumes[k] = geom[k].volume;
  }
  const VolumeSampler sampler(volumes);
  if (sampler.empty() || samples <= 0) {
    finish(r);
    return r;
  }
  std::mt19937_64 rng(seed);
  std::vector<P3> pts(static_cast<std::size_t>(samples));
  for (auto& q : pts) q = random_point(geom[sampler(rng)], rng);
  std::vector<double> summed(pts.size(), 0.0), clipped(pts.size(), 0.0), bound(pts.size(), 0.0);
  const SampleBins bins(pts);

  // The summed interpolated dt of every tetrahedron containing each sample.
  for (const TetGeom& g : geom) {
    P3 lo = g.p[0], hi = g.p[0];
    for (const auto& p : g.p)
      for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
    bins.for_each_in_box(lo, hi, [&](std::size_t i) {
      double v;
      if (interpolate(g, pts[i], v)) {
        summed[i] += v;
        bound[i] += g.sensitivity + std::abs(v);
      }
    });
  }
  // Independently: the line x(l) = sum_j q_j b_j + l d clipped against each 4-simplex, by its
  // 4D barycentric coordinates beta_i(l) = a_i + l c_i >= 0.
  for (std::size_t s = 0; s < mesh.simplices.size(); ++s) {
    P4 v[5];
    P3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    double mag = 0, longest = 0;
    for (int k = 0; k < 5; ++k) {
      v[k] = mesh.points[mesh.simplices[s][k]];
      const P3 u = frame.project(v[k]);
      for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], u[c]), hi[c] = std::max(hi[c], u[c]);
      for (double c : v[k]) mag = std::max(mag, std::abs(c));
    }
    longest = longest_edge(v);
    // Only culling: widen the box so that rounding in the projection cannot drop a sample.
    for (int c = 0; c < 3; ++c) {
      const double pad = 1e-9 * (hi[c] - lo[c]) + 8 * kEps * (std::abs(lo[c]) + std::abs(hi[c]));
      lo[c] -= pad;
      hi[c] += pad;
    }
    double m[4][4], cof[4][4];
    for (int row = 0; row < 4; ++row)
      for (int c = 0; c < 4; ++c) m[row][c] = v[row + 1][c] - v[0][c];
    const double det = det4_with_cofactors(m, cof);
    bool any = false;
    bins.for_each_in_box(lo, hi, [&](std::size_t i) {
      any = true;
      if (det == 0) return;
      const FibreClip clip = clip_fibre(v, cof, det, mag, longest, pts[i], frame);
      if (!std::isfinite(clip.slack)) return;
      if (!clip.meets) return;  // misses, even allowing for rounding
      clipped[i] += clip.length;
      bound[i] += clip.slack;
    });
    (void)any;
  }
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double error = std::abs(summed[i] - clipped[i]);
    const double b = kSafety * kEps * bound[i];
    if (!std::isfinite(b) && std::isfinite(error)) {  // a sliver below rounding: not checkable
      ++r.skipped_items;
      continue;
    }
    std::string detail;
    if (error > r.worst_ratio * b) {
      std::ostringstream os;
      os.precision(17);
      os << "sample " << i << " at " << point_text(pts[i]) << ": summed dt " << summed[i]
         << ", clipped fibre " << clipped[i] << ", bound " << b;
      detail = os.str();
    }
    note(r, i, error, b, clipped[i], detail);
  }
  finish(r);
  return r;
}

ThicknessReport check_thick_vertices(const SimplexMesh4& mesh, const ThickTetMesh& tets,
                                     const ProjectionFrame& frame) {
  ThicknessReport r;
  r.name = "thick-vertex";
  r.worst_kind = "simplex";
  const std::size_t ns = mesh.simplices.size(), inputs = mesh.points.size();
  constexpr std::uint32_t kNone = ~std::uint32_t{0}, kMany = kNone - 1;
  std::vector<std::uint32_t> thick(ns, kNone);
  std::vector<std::uint8_t> has_tets(ns, 0);
  std::vector<std::size_t> tet_of(ns, 0);  // one tet of each simplex (its class code)
  bool structural = false;  // a layout failure is the worst offender: the first one is kept
  auto fail = [&](std::uint64_t index, const std::string& what) {
    ++r.checked;
    ++r.failures;
    if (!structural) {
      structural = true;
      r.worst_ratio = INFINITY;
      r.worst_index = static_cast<std::int64_t>(index);
      r.worst = what;
    }
  };
  // The layout of the contract: per tet, the projected input points carry dt = 0, and at most
  // one point after them (its simplex's R).
  for (std::size_t k = 0; k < tets.tets.size(); ++k) {
    const std::uint32_t s = tets.tet_source[k];
    if (s >= ns) continue;  // reported by check_simplex_volumes
    has_tets[s] = 1;
    tet_of[s] = k;
    for (auto v : tets.tets[k]) {
      if (v < inputs) {
        if (v < tets.dt.size() && tets.dt[v] != 0.0 && thick[s] != kMany) {
          thick[s] = kMany;
          fail(s, "simplex " + std::to_string(s) + ": projected input point " + std::to_string(v) +
                      " carries dt = " + std::to_string(tets.dt[v]) + " (a silhouette vertex has 0)");
        }
      } else if (thick[s] == kNone) {
        thick[s] = v;
      } else if (thick[s] != v && thick[s] != kMany) {
        fail(s, "simplex " + std::to_string(s) + " has tets with two thick vertices " +
                    std::to_string(thick[s]) + " and " + std::to_string(v));
        thick[s] = kMany;
      }
    }
  }
  for (std::size_t s = 0; s < ns; ++s) {
    if (!has_tets[s] || thick[s] == kMany) continue;  // flat (no tets) or already failed
    if (thick[s] == kNone) {
      fail(s, "simplex " + std::to_string(s) + " has tetrahedra but no thick vertex R");
      continue;
    }
    const std::uint32_t rv = thick[s];
    if (rv >= tets.points.size() || rv >= tets.dt.size()) continue;  // check_finite's
    P4 v[5];
    double mag = 0, longest = 0;
    for (int k = 0; k < 5; ++k) {
      v[k] = mesh.points[mesh.simplices[s][k]];
      for (double c : v[k]) mag = std::max(mag, std::abs(c));
    }
    // The class from the exact signs must be the one the tets were emitted for.
    const Projected5 in = project5(v, frame);
    const ProjectionClass exact_class = projection_class_from_signs(in.sign);
    const std::uint8_t cls = tet_of[s] < tets.tet_class.size() ? tets.tet_class[tet_of[s]] : 0;
    if (cls != static_cast<std::uint8_t>(exact_class)) {
      fail(s, "simplex " + std::to_string(s) + "'s tets are of class " +
                  std::string(projection_class_name(static_cast<ProjectionClass>(
                      cls < kProjectionClassCount ? cls : 0))) +
                  " (code " + std::to_string(cls) + "), its exact signs give class " +
                  std::string(projection_class_name(exact_class)));
      continue;
    }
    if (!std::isfinite(tets.dt[rv])) {  // not a rounding matter: the bound would be NaN too
      fail(s, "simplex " + std::to_string(s) + ": R " + std::to_string(rv) +
                  " carries a non-finite dt " + std::to_string(tets.dt[rv]));
      continue;
    }
    // Classes 3 to 5 put R on the shadow's boundary, where a clip in double cannot decide
    // whether R's fibre is inside: R and dt are judged against the exact R* and dt* (above).
    if (exact_class != ProjectionClass::c1 && exact_class != ProjectionClass::c2) {
      const P3& q = tets.points[rv];
      const double dt = tets.dt[rv];
      const SideRounding pos = rounding_of_mean(in, 1), neg = rounding_of_mean(in, -1);
      const SideRounding& lone = pos.n == 1 ? pos : neg;  // 3(b), 4, 5: the Radon point's vertex
      const bool segment = lone.n != 1;                  // 3(a): the crossing of two segments
      if (!segment && q != in.u[lone.idx[0]]) {
        const P3& want = in.u[lone.idx[0]];
        const double error = std::sqrt((q[0] - want[0]) * (q[0] - want[0]) +
                                       (q[1] - want[1]) * (q[1] - want[1]) +
                                       (q[2] - want[2]) * (q[2] - want[2]));
        std::ostringstream os;
        os.precision(17);
        os << "simplex " << s << " (class " << projection_class_name(exact_class) << "): R " << rv
           << " at " << point_text(q) << ", its Radon point is vertex " << lone.idx[0] << " at "
           << point_text(want);
        note(r, s, error > 0 ? error : INFINITY, 0.0, 0.0, os.str());  // any bit off fails
        continue;
      }
      double smax = 0;
      for (double x : in.s) smax = std::max(smax, std::abs(x));
      const auto s_of = [&](int k) { return in.s[k]; };
      // dt = s+ - s-: each mean off by its weights' rounding times its spread, plus the
      // rounding of the sums and the final difference (kSafety u of the largest |s|).
      const double dt_bound = pos.per_spread * spread(pos, s_of) +
                              neg.per_spread * spread(neg, s_of) + 2 * kSafety * kEps * smax;
      P3 position_bound{0, 0, 0};
      if (segment)  // the crossing, constructed from either side's two points
        for (int c = 0; c < 3; ++c) {
          const auto u_of = [&](int k) { return in.u[k][c]; };
          double umax = 0;
          for (const auto& u : in.u) umax = std::max(umax, std::abs(u[c]));
          position_bound[c] = std::max(pos.per_spread * spread(pos, u_of),
                                       neg.per_spread * spread(neg, u_of)) +
                              kSafety * kEps * umax;
        }
      if (!std::isfinite(dt_bound) ||
          !std::isfinite(position_bound[0] + position_bound[1] + position_bound[2])) {
        ++r.checked;  // its layout was; its weights are below rounding
        ++r.skipped_items;
        continue;
      }
      const RadonVerdict verdict = judge_radon_exactly(in, q, dt, segment, position_bound, dt_bound);
      std::string detail;
      std::ostringstream os;
      os.precision(17);
      if (!verdict.position_ok) {
        os << "simplex " << s << " (class " << projection_class_name(exact_class) << "): R " << rv
           << " at " << point_text(q) << " is " << verdict.position_error
           << " from the Radon point along axis " << verdict.position_axis << ", bound "
           << position_bound[verdict.position_axis];
        note(r, s, INFINITY, 0.0, 0.0, os.str());
        continue;
      }
      if (verdict.dt_error > r.worst_ratio * dt_bound || !verdict.dt_ok) {
        os << "simplex " << s << " (class " << projection_class_name(exact_class) << "): R " << rv
           << " at " << point_text(q) << " carries dt " << dt << ", its fibre (the longest) is "
           << verdict.exact_dt << ", bound " << dt_bound;
        detail = os.str();
      }
      // The exact verdict decides; the reported error is its double rounding.
      const double error = verdict.dt_ok ? std::min(verdict.dt_error, dt_bound)
                                         : std::max(verdict.dt_error, std::nextafter(dt_bound, INFINITY));
      note(r, s, error, dt_bound, verdict.exact_dt, detail);
      continue;
    }
    longest = longest_edge(v);
    double m[4][4], cof[4][4];
    for (int row = 0; row < 4; ++row)
      for (int c = 0; c < 4; ++c) m[row][c] = v[row + 1][c] - v[0][c];
    const double det = det4_with_cofactors(m, cof);
    const P3& q = tets.points[rv];
    const double dt = tets.dt[rv];
    if (det == 0) {
      ++r.skipped_items;
      continue;
    }
    // R and its dt are constructed: R off by eps (|R| + extent) moves the fibre's length by up
    // to position_gradient times that; dt carries an absolute error of the coordinates' size.
    const double rmag = std::max({std::abs(q[0]), std::abs(q[1]), std::abs(q[2])});
    const double shift = kSafety * kEps * (rmag + longest);
    auto judge = [&](const P3& at, double moved) {
      const FibreClip clip = clip_fibre(v, cof, det, mag, longest, at, frame);
      const double bound = kSafety * kEps * (clip.slack + mag + std::abs(dt)) +
                           clip.position_gradient * (shift + moved);
      return std::pair<FibreClip, double>{clip, bound};
    };
    auto [clip, bound] = judge(q, 0.0);
    // R within rounding of the shadow's boundary (a near-degenerate class 1 or 2) may clip to
    // nothing: judge it also a rounding step towards the shadow's centroid, and keep the better.
    if (!(std::abs(dt - clip.length) <= bound)) {
      P3 centroid{0, 0, 0};
      for (int k = 0; k < 5; ++k) {
        const P3 u = frame.project(v[k]);
        for (int c = 0; c < 3; ++c) centroid[c] += u[c] / 5;
      }
      double dist = 0;
      for (int c = 0; c < 3; ++c) dist += (centroid[c] - q[c]) * (centroid[c] - q[c]);
      dist = std::sqrt(dist);
      if (dist > 0) {
        P3 inward;
        for (int c = 0; c < 3; ++c) inward[c] = q[c] + (centroid[c] - q[c]) * (shift / dist);
        const auto other = judge(inward, shift);
        if (std::abs(dt - other.first.length) * bound < std::abs(dt - clip.length) * other.second)
          std::tie(clip, bound) = other;
      }
    }
    if (!std::isfinite(bound)) {  // a simplex of volume below rounding, or R on a sliver
      ++r.skipped_items;
      continue;
    }
    const double error = std::abs(dt - clip.length);
    std::string detail;
    if (error > r.worst_ratio * bound) {
      std::ostringstream os;
      os.precision(17);
      os << "simplex " << s << ": R " << rv << " at " << point_text(q) << " carries dt " << dt
         << ", its fibre through s is " << clip.length
         << (clip.meets ? "" : " (R is outside the shadow)") << ", bound " << bound;
      detail = os.str();
    }
    note(r, s, error, bound, clip.length, detail);
  }
  finish(r);
  return r;
}

namespace {

// What a cell's summed dt must be at a point q of its shadow, with the bound of that value's
// own error (beyond the interpolation's rounding, which the sampler adds).
struct Expectation {
  double value = 0, bound = 0;
};

// In every cell of `cells` (simplex_cell ids), at `samples_per_cell` random points of the cell's
// tetrahedra, the summed interpolated dt of the cell's tetrahedra against expected(c, q) (c: the
// index into `cells`). The worst sample of a cell is noted for it.
template <class Expected>
void check_cells(ThicknessReport& r, const SimplexMesh4& mesh, const ThickTetMesh& tets,
                 const std::vector<std::uint64_t>& cells, int samples_per_cell,
                 std::uint64_t seed, Expected&& expected) {
  std::unordered_map<std::uint64_t, std::size_t> index;
  for (std::size_t c = 0; c < cells.size(); ++c) index.emplace(cells[c], c);
  std::vector<std::vector<std::size_t>> members(cells.size());
  for (std::size_t k = 0; k < tets.tets.size(); ++k) {
    const std::uint32_t s = tets.tet_source[k];
    if (s >= mesh.simplex_cell.size()) continue;
    const auto it = index.find(mesh.simplex_cell[s]);
    if (it != index.end()) members[it->second].push_back(k);
  }
  std::mt19937_64 rng(seed);
  for (std::size_t c = 0; c < cells.size(); ++c) {
    std::vector<TetGeom> geom;
    std::vector<double> volumes;
    for (std::size_t k : members[c]) {
      geom.push_back(tet_geom(tets, k, simplex_magnitude(mesh, tets.tet_source[k])));
      volumes.push_back(geom.back().volume);
    }
    const VolumeSampler sampler(volumes);
    if (sampler.empty()) {  // a collapsed cell: its shadow has no volume to sample
      ++r.skipped_items;
      continue;
    }
    double worst_error = 0, worst_bound = 1, worst_sum = 0, worst_expected = 0, worst = -1;
    P3 worst_point{};
    for (int n = 0; n < samples_per_cell; ++n) {
      const P3 q = random_point(geom[sampler(rng)], rng);
      double sum = 0, sens = 0;
      for (const TetGeom& g : geom) {
        double v;
        if (interpolate(g, q, v)) sum += v, sens += g.sensitivity + std::abs(v);
      }
      const Expectation e = expected(c, q);
      // The rounding term only grows for thin tetrahedra, whose barycentric coordinates are
      // ill-conditioned.
      const double b = e.bound + kSafety * kEps * sens;
      const double error = std::abs(sum - e.value);
      if (!std::isfinite(b) && std::isfinite(error)) continue;  // on a sliver below rounding
      const double ratio = std::isnan(error) ? INFINITY : error / b;
      if (ratio > worst) {
        worst = ratio;
        worst_error = error;
        worst_bound = b;
        worst_sum = sum;
        worst_expected = e.value;
        worst_point = q;
      }
    }
    if (worst < 0) {  // every sample fell on an uncheckable sliver
      ++r.skipped_items;
      continue;
    }
    std::string detail;
    if (!(worst_error <= r.worst_ratio * worst_bound)) {
      std::ostringstream os;
      os.precision(17);
      os << "cell " << cells[c] << " at " << point_text(worst_point) << ": summed dt " << worst_sum
         << ", expected " << worst_expected << " (" << members[c].size() << " tets)";
      detail = os.str();
    }
    note(r, cells[c], worst_error, worst_bound, worst_expected, detail);
  }
}

}  // namespace

ThicknessReport check_constant_thickness(const SimplexMesh4& mesh, const ThickTetMesh& tets,
                                         std::span<const ConstantCell> cells,
                                         int samples_per_cell, std::uint64_t seed) {
  ThicknessReport r;
  r.name = "constant-thickness";
  r.worst_kind = "cell";
  std::vector<std::uint64_t> ids;
  for (const auto& c : cells) ids.push_back(c.cell);
  // 1e-12 relative is the stated target for the constant plate.
  check_cells(r, mesh, tets, ids, samples_per_cell, seed, [&](std::size_t c, const P3&) {
    return Expectation{cells[c].thickness, 1e-12 * std::abs(cells[c].thickness)};
  });
  finish(r);
  return r;
}

double linear_fibre_length(const LinearField& field, const std::array<double, 3>& p, double t0,
                           double t1) {
  const double a = field.gradient[0] * p[0] + field.gradient[1] * p[1] +
                   field.gradient[2] * p[2] + field.offset;
  const double b = field.gradient[3];
  if (b == 0) return field.alpha <= a && a <= field.beta ? t1 - t0 : 0.0;
  double lo = (field.alpha - a) / b, hi = (field.beta - a) / b;
  if (lo > hi) std::swap(lo, hi);
  lo = std::max(lo, t0);
  hi = std::min(hi, t1);
  return hi > lo ? hi - lo : 0.0;
}

ThicknessReport check_linear_thickness(const SimplexMesh4& mesh, const ThickTetMesh& tets,
                                       const LinearField& field, int samples_per_cell,
                                       std::uint64_t seed) {
  ThicknessReport r;
  r.name = "linear-thickness";
  r.worst_kind = "cell";
  if (field.cell_count == 0 || field.times.size() < 2) {
    finish(r);
    return r;
  }
  // Every crossed space-time cell that has tetrahedra, in increasing order.
  std::vector<std::uint64_t> ids;
  for (std::size_t k = 0; k < tets.tets.size(); ++k)
    if (tets.tet_source[k] < mesh.simplex_cell.size())
      ids.push_back(mesh.simplex_cell[tets.tet_source[k]]);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  const double gs = std::sqrt(field.gradient[0] * field.gradient[0] +
                              field.gradient[1] * field.gradient[1] +
                              field.gradient[2] * field.gradient[2]);
  const double bt = std::abs(field.gradient[3]);
  check_cells(r, mesh, tets, ids, samples_per_cell, seed, [&](std::size_t c, const P3& q) {
    const std::size_t step = static_cast<std::size_t>(ids[c] / field.cell_count);
    if (step + 1 >= field.times.size()) return Expectation{NAN, 0.0};
    const double t0 = field.times[step], t1 = field.times[step + 1];
    const P3 x = world_position(tets.origin, q);  // the field is given in world coordinates
    const double mag = std::max({std::abs(x[0]), std::abs(x[1]), std::abs(x[2]), std::abs(t0),
                                 std::abs(t1)});
    // The node values are the field rounded (eps |f|) and the crossings are placed by rounded
    // interpolation (eps (|x| + extent) in position): the fibre's ends along t move by those
    // over the field's rate along t, |f| / |f_t| and (|grad_x f| / |f_t|) (|x| + extent).
    const double fmag = std::abs(field.alpha) + std::abs(field.beta) + gs * mag + std::abs(field.offset);
    const double ends = bt > 0 ? (fmag + gs * mag) / bt + mag : 0.0;
    return Expectation{linear_fibre_length(field, x, t0, t1),
                       1e-12 * (t1 - t0) + kSafety * kEps * ends};
  });
  finish(r);
  return r;
}

ThicknessReport check_finite(const ThickTetMesh& tets) {
  ThicknessReport r;
  r.name = "finite";
  r.worst_kind = "point or tet";
  const std::size_t n = tets.points.size();
  auto fail = [&](std::uint64_t i, const std::string& what) {
    if (r.failures++ == 0) {
      r.worst_index = static_cast<std::int64_t>(i);
      r.worst = what;
      r.worst_ratio = INFINITY;
    }
  };
  if (tets.t.size() != n || tets.dt.size() != n) fail(0, "t or dt has the wrong length");
  for (std::size_t i = 0; i < n; ++i) {
    ++r.checked;
    for (double c : tets.points[i])
      if (!std::isfinite(c)) fail(i, "point " + std::to_string(i) + " has a non-finite coordinate");
    if (i < tets.t.size() && !std::isfinite(tets.t[i])) fail(i, "t of point " + std::to_string(i));
    if (i < tets.dt.size() && !std::isfinite(tets.dt[i])) fail(i, "dt of point " + std::to_string(i));
  }
  for (std::size_t k = 0; k < tets.tets.size(); ++k)
    for (auto v : tets.tets[k])
      if (v >= n) fail(k, "tet " + std::to_string(k) + " index out of range");
  if (tets.tet_class.size() != tets.tets.size() || tets.tet_source.size() != tets.tets.size())
    fail(0, "tet_class or tet_source has the wrong length");
  finish(r);
  return r;
}

}  // namespace tviv
