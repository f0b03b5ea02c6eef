#pragma once
// tviv's orientation predicates, in one place: the sign of an orientation determinant, exactly.
//
//   orient3d(p, q, r, s)  = sign det[q - p, r - p, s - p]               (points of R^3)
//   orient4d(p0, ..., p4) = sign det[p1 - p0, p2 - p0, p3 - p0, p4 - p0] (points of R^4)
//
// +1 / 0 / -1, exact for any finite double input (NaN and infinities are the caller's to refuse) (the sign of the determinant of the real
// numbers the doubles denote). Positive means: in orient3d, s on the side of the plane (p, q, r)
// that det[e1, e2, e3] > 0 calls positive (the tetrahedron (0, e1, e2, e3) is +1); CGAL's
// CGAL::orientation and Orientation_d agree with both.
//
// How: a static filter first. The determinant of the rounded differences is evaluated in double
// in a fixed order, together with its permanent P (the same expression over absolute values).
// With u = 2^-53, every expanded term passes through at most n = 8 (3D: 3 differences, 2
// products, 3 sums) or n = 13 (4D: 4 differences, 3 products, 6 sums) roundings, so the computed
// value is off by at most gamma_n times the exact permanent, gamma_n = n u / (1 - n u) (Higham,
// Accuracy and Stability of Numerical Algorithms, ch. 3). The permanent computed from the rounded
// differences is at least the exact one times (1 - u)^n, so the error is below
// 8 u (1 + 17 u) P < 9 u P (3D) and 13 u (1 + 27 u) P < 14 u P (4D): outside that band the
// double sign is the exact sign. The band's slack (about u P) also covers underflow, which the (1 + delta)
// model ignores, as long as 2^-400 <= P < infinity and every difference that multiplies a
// computed product later (q - p in 3D; p1 - p0 and p2 - p0 in 4D) is at most 2^200 in magnitude:
// an underflowed intermediate is then off by at most 2^-1074 times at most two such factors,
// while its own share of P is at least 2^-400 times them. A finite P also rules out overflow (an
// infinite intermediate makes P infinite or NaN). Otherwise, or inside the band, CGAL decides exactly
// (Epick for 3D, Epick_d<4> for 4D: their own filters, then exact arithmetic). An exactly zero
// permanent with no nonzero difference below 2^-250 (so no product could underflow) certifies an
// exact zero without CGAL: grid degeneracies (points on one axis-aligned line or plane) do this.
// CGAL is included only by orientation_predicates.cpp, not by this header (DESIGN.md section 8).
//
// Counters: when built with TVIV_PREDICATE_STATS (CMake option), each predicate called with a
// PredicateStats* adds to its calls and filter_failures; otherwise the counting code is compiled
// out and the object stays zero. The counters live in an object the caller owns, not in globals:
// a parallel caller gives each worker (or chunk) its own and sums them afterwards, so counting
// needs no atomics, no thread-local state and gives the same totals at any thread count.
#include <array>
#include <cmath>
#include <cstdint>

namespace tviv {

#ifdef TVIV_PREDICATE_STATS
inline constexpr bool kPredicateStats = true;
#else
inline constexpr bool kPredicateStats = false;
#endif

struct PredicateStats {
  std::uint64_t calls = 0;            // predicates evaluated
  std::uint64_t filter_failures = 0;  // of those, decided by the exact fallback
  PredicateStats& operator+=(const PredicateStats& o) {
    calls += o.calls;
    filter_failures += o.filter_failures;
    return *this;
  }
};

// The filter's verdict: the double determinant and whether its sign is certain.
struct FilteredDeterminant {
  double value = 0;
  bool certain = false;
};

namespace predicate_detail {
constexpr double kUnit = 0x1p-53;
constexpr double kBound3 = 9 * kUnit;   // > gamma_8 (1 - u)^-8, see above
constexpr double kBound4 = 14 * kUnit;  // > gamma_13 (1 - u)^-13
constexpr double kMaxDifference = 0x1p200;
constexpr double kMinPermanent = 0x1p-400;
constexpr double kMinNonzeroForZero = 0x1p-250;
constexpr double kMaxFinite = 0x1.fffffffffffffp1023;

inline FilteredDeterminant verdict(double det, double permanent, double bound, double max_abs,
                                   const double* d, int n) {
  if (max_abs <= kMaxDifference && permanent >= kMinPermanent && permanent <= kMaxFinite)
    return {det, std::abs(det) > bound * permanent};
  if (permanent == 0) {
    for (int i = 0; i < n; ++i)
      if (d[i] != 0 && std::abs(d[i]) < kMinNonzeroForZero) return {det, false};
    return {0.0, true};  // every term has a zero factor (an overflow would not give 0)
  }
  return {det, false};
}
}  // namespace predicate_detail

// det[q - p, r - p, s - p] in double, with the filter's verdict.
inline FilteredDeterminant orient3d_filtered(const std::array<double, 3>& p,
                                             const std::array<double, 3>& q,
                                             const std::array<double, 3>& r,
                                             const std::array<double, 3>& s) {
  const double d[9] = {q[0] - p[0], q[1] - p[1], q[2] - p[2], r[0] - p[0], r[1] - p[1],
                       r[2] - p[2], s[0] - p[0], s[1] - p[1], s[2] - p[2]};
  const double ax = d[0], ay = d[1], az = d[2], bx = d[3], by = d[4], bz = d[5], cx = d[6],
               cy = d[7], cz = d[8];
  const double m1 = by * cz, m2 = bz * cy, m3 = bz * cx, m4 = bx * cz, m5 = bx * cy, m6 = by * cx;
  const double det = ax * (m1 - m2) + ay * (m3 - m4) + az * (m5 - m6);
  const double permanent = std::abs(ax) * (std::abs(m1) + std::abs(m2)) +
                           std::abs(ay) * (std::abs(m3) + std::abs(m4)) +
                           std::abs(az) * (std::abs(m5) + std::abs(m6));
  const double max_abs = std::max(std::abs(ax), std::max(std::abs(ay), std::abs(az)));
  return predicate_detail::verdict(det, permanent, predicate_detail::kBound3, max_abs, d, 9);
}

// det[p1 - p0, ..., p4 - p0] in double, with the filter's verdict.
inline FilteredDeterminant orient4d_filtered(const std::array<double, 4>& p0,
                                             const std::array<double, 4>& p1,
                                             const std::array<double, 4>& p2,
                                             const std::array<double, 4>& p3,
                                             const std::array<double, 4>& p4) {
  double m[4][4], a[4][4];
  const std::array<double, 4>* q[4] = {&p1, &p2, &p3, &p4};
  double max_abs = 0;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      m[r][c] = (*q[r])[c] - p0[c];
      a[r][c] = std::abs(m[r][c]);
      if (r < 2) max_abs = std::max(max_abs, a[r][c]);
    }
  // Laplace expansion along row 0, with the 2x2 minors of rows 2 and 3 (as simplex_volume4).
  auto minors = [](const double (&x)[4][4], bool abs_sum, double (&s)[6]) {
    const int pair[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    for (int k = 0; k < 6; ++k) {
      const int i = pair[k][0], j = pair[k][1];
      s[k] = abs_sum ? x[2][i] * x[3][j] + x[2][j] * x[3][i] : x[2][i] * x[3][j] - x[2][j] * x[3][i];
    }
  };
  double s[6], sa[6];
  minors(m, false, s);
  minors(a, true, sa);
  // s: 01 02 03 12 13 23
  const double c0 = m[1][1] * s[5] - m[1][2] * s[4] + m[1][3] * s[3];
  const double c1 = m[1][0] * s[5] - m[1][2] * s[2] + m[1][3] * s[1];
  const double c2 = m[1][0] * s[4] - m[1][1] * s[2] + m[1][3] * s[0];
  const double c3 = m[1][0] * s[3] - m[1][1] * s[1] + m[1][2] * s[0];
  const double det = m[0][0] * c0 - m[0][1] * c1 + m[0][2] * c2 - m[0][3] * c3;
  const double a0 = a[1][1] * sa[5] + a[1][2] * sa[4] + a[1][3] * sa[3];
  const double a1 = a[1][0] * sa[5] + a[1][2] * sa[2] + a[1][3] * sa[1];
  const double a2 = a[1][0] * sa[4] + a[1][1] * sa[2] + a[1][3] * sa[0];
  const double a3 = a[1][0] * sa[3] + a[1][1] * sa[1] + a[1][2] * sa[0];
  const double permanent = a[0][0] * a0 + a[0][1] * a1 + a[0][2] * a2 + a[0][3] * a3;
  return predicate_detail::verdict(det, permanent, predicate_detail::kBound4, max_abs, &m[0][0],
                                   16);
}

// The exact fallbacks alone (CGAL; out of line). No filter of ours, no counting.
int orient3d_exact(const std::array<double, 3>& p, const std::array<double, 3>& q,
                   const std::array<double, 3>& r, const std::array<double, 3>& s);
int orient4d_exact(const std::array<double, 4>& p0, const std::array<double, 4>& p1,
                   const std::array<double, 4>& p2, const std::array<double, 4>& p3,
                   const std::array<double, 4>& p4);

// Filter, then exact. `stats` may be null.
inline int orient3d(const std::array<double, 3>& p, const std::array<double, 3>& q,
                    const std::array<double, 3>& r, const std::array<double, 3>& s,
                    PredicateStats* stats = nullptr) {
  const FilteredDeterminant f = orient3d_filtered(p, q, r, s);
  if constexpr (kPredicateStats)
    if (stats) {
      ++stats->calls;
      stats->filter_failures += !f.certain;
    }
  if (f.certain) return (f.value > 0) - (f.value < 0);
  return orient3d_exact(p, q, r, s);
}

inline int orient4d(const std::array<double, 4>& p0, const std::array<double, 4>& p1,
                    const std::array<double, 4>& p2, const std::array<double, 4>& p3,
                    const std::array<double, 4>& p4, PredicateStats* stats = nullptr) {
  const FilteredDeterminant f = orient4d_filtered(p0, p1, p2, p3, p4);
  if constexpr (kPredicateStats)
    if (stats) {
      ++stats->calls;
      stats->filter_failures += !f.certain;
    }
  if (f.certain) return (f.value > 0) - (f.value < 0);
  return orient4d_exact(p0, p1, p2, p3, p4);
}

}  // namespace tviv
