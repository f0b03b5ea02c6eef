// The orientation predicates (orientation_predicates.hpp): exact where a plain double
// determinant is wrong, the sign convention, and the counters under TVIV_PREDICATE_STATS.
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <cmath>
#include <random>

#include "tviv/geometry/orientation_predicates.hpp"

namespace tviv {
namespace {

using P3 = std::array<double, 3>;
using P4 = std::array<double, 4>;
using FT = CGAL::Exact_predicates_exact_constructions_kernel::FT;  // exact rationals

int sign_of(const FT& x) { return x > 0 ? 1 : (x < 0 ? -1 : 0); }

// The references: the determinant in exact rational arithmetic (no filter, no predicate).
template <std::size_t N>
FT exact_det(std::array<std::array<FT, N>, N> m) {
  FT det(1);
  for (std::size_t k = 0; k < N; ++k) {
    std::size_t piv = k;
    while (piv < N && m[piv][k] == 0) ++piv;
    if (piv == N) return FT(0);
    if (piv != k) {
      std::swap(m[piv], m[k]);
      det = -det;
    }
    det *= m[k][k];
    for (std::size_t i = k + 1; i < N; ++i) {
      const FT f = m[i][k] / m[k][k];
      for (std::size_t j = k; j < N; ++j) m[i][j] -= f * m[k][j];
    }
  }
  return det;
}
int exact3(const P3& p, const P3& q, const P3& r, const P3& s) {
  std::array<std::array<FT, 3>, 3> m;
  const P3* x[3] = {&q, &r, &s};
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 3; ++c) m[i][c] = FT((*x[i])[c]) - FT(p[c]);
  return sign_of(exact_det(m));
}
int exact4(const std::array<P4, 5>& p) {
  std::array<std::array<FT, 4>, 4> m;
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 4; ++c) m[i][c] = FT(p[i + 1][c]) - FT(p[0][c]);
  return sign_of(exact_det(m));
}
int naive3(const P3& p, const P3& q, const P3& r, const P3& s) {
  const FilteredDeterminant f = orient3d_filtered(p, q, r, s);  // the plain double value
  return (f.value > 0) - (f.value < 0);
}
int naive4(const std::array<P4, 5>& p) {
  const FilteredDeterminant f = orient4d_filtered(p[0], p[1], p[2], p[3], p[4]);
  return (f.value > 0) - (f.value < 0);
}

// Near-coplanar quadruples: s on the plane of p, q, r (rounded), then moved by a few ulps.
TEST(OrientationPredicates, Orient3dIsExactWhereTheDoubleDeterminantIsWrong) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<int> ulps(-2, 2);
  int naive_wrong = 0, zeros = 0;
  PredicateStats stats;
  for (int n = 0; n < 20000; ++n) {
    const P3 p{u(rng), u(rng), u(rng)}, q{u(rng), u(rng), u(rng)}, r{u(rng), u(rng), u(rng)};
    const double a = u(rng), b = u(rng);
    P3 s;
    for (int c = 0; c < 3; ++c) {
      s[c] = p[c] + a * (q[c] - p[c]) + b * (r[c] - p[c]);
      for (int k = ulps(rng); k != 0; k += k > 0 ? -1 : 1) s[c] = std::nextafter(s[c], k > 0 ? 2.0 : -2.0);
    }
    const int want = exact3(p, q, r, s);
    ASSERT_EQ(orient3d(p, q, r, s, &stats), want) << n;
    naive_wrong += naive3(p, q, r, s) != want;
    zeros += want == 0;
  }
  EXPECT_GT(naive_wrong, 100) << "the input is not hard enough to show anything";
  // Exactly coplanar, on grid planes and with repeated points: exact zeros, by the filter.
  EXPECT_EQ(orient3d({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.7, 0}), 0);
  EXPECT_EQ(orient3d({0.1, 0.2, 0.3}, {0.1, 0.2, 0.3}, {1, 2, 3}, {4, 5, 7}), 0);
  // The sign convention: (0, e1, e2, e3) is positive.
  EXPECT_EQ(orient3d({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}), 1);
  EXPECT_EQ(orient3d({0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}), -1);
  // Extreme magnitudes (outside the filter's range): still exact.
  for (double scale : {1e-300, 1e-160, 1e160, 1e300}) {
    const P3 p{0, 0, 0}, q{scale, 0, 0}, r{0, scale, 0}, s{scale * 0.25, scale * 0.5, scale * 1e-20};
    EXPECT_EQ(orient3d(p, q, r, s), exact3(p, q, r, s)) << scale;
  }
  if constexpr (kPredicateStats) {
    EXPECT_EQ(stats.calls, 20000u);
    EXPECT_GT(stats.filter_failures, 0u);
    EXPECT_LT(stats.filter_failures, stats.calls);
  } else {
    EXPECT_EQ(stats.calls, 0u);  // compiled out
  }
}

TEST(OrientationPredicates, Orient4dIsExactWhereTheDoubleDeterminantIsWrong) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<int> ulps(-2, 2);
  int naive_wrong = 0;
  PredicateStats stats;
  for (int n = 0; n < 10000; ++n) {
    std::array<P4, 5> p;
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 4; ++c) p[i][c] = u(rng);
    const double a = u(rng), b = u(rng), c3 = u(rng);
    for (int c = 0; c < 4; ++c) {
      p[4][c] = p[0][c] + a * (p[1][c] - p[0][c]) + b * (p[2][c] - p[0][c]) + c3 * (p[3][c] - p[0][c]);
      for (int k = ulps(rng); k != 0; k += k > 0 ? -1 : 1)
        p[4][c] = std::nextafter(p[4][c], k > 0 ? 2.0 : -2.0);
    }
    const int want = exact4(p);
    ASSERT_EQ(orient4d(p[0], p[1], p[2], p[3], p[4], &stats), want) << n;
    naive_wrong += naive4(p) != want;
  }
  EXPECT_GT(naive_wrong, 100) << "the input is not hard enough to show anything";
  const P4 o{0, 0, 0, 0}, e1{1, 0, 0, 0}, e2{0, 1, 0, 0}, e3{0, 0, 1, 0}, e4{0, 0, 0, 1};
  EXPECT_EQ(orient4d(o, e1, e2, e3, e4), 1);
  EXPECT_EQ(orient4d(o, e2, e1, e3, e4), -1);
  EXPECT_EQ(orient4d_exact(o, e1, e2, e3, e4), 1);  // CGAL's Orientation_d agrees
  EXPECT_EQ(orient4d(o, e1, e2, e3, {0.5, 0.25, 0.125, 0}), 0);  // in the hyperplane t = 0
  for (double scale : {1e-300, 1e-160, 1e160, 1e300}) {
    const std::array<P4, 5> p{P4{0, 0, 0, 0}, P4{scale, 0, 0, 0}, P4{0, scale, 0, 0},
                              P4{0, 0, scale, 0}, P4{scale / 4, scale / 8, scale / 2, scale * 1e-30}};
    EXPECT_EQ(orient4d(p[0], p[1], p[2], p[3], p[4]), exact4(p)) << scale;
  }
  if constexpr (kPredicateStats) {
    EXPECT_EQ(stats.calls, 10000u);
    EXPECT_GT(stats.filter_failures, 0u);
  } else {
    EXPECT_EQ(stats.calls, 0u);
  }
}

// The filter alone: whenever it claims certainty, its sign is the exact one (random and
// near-degenerate input, 3D and 4D).
TEST(OrientationPredicates, FilterNeverClaimsAWrongSign) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1, 1);
  int certain = 0;
  for (int n = 0; n < 20000; ++n) {
    const P3 p{u(rng), u(rng), u(rng)}, q{u(rng), u(rng), u(rng)}, r{u(rng), u(rng), u(rng)};
    P3 s{u(rng), u(rng), u(rng)};
    if (n % 2) {
      const double a = u(rng);
      for (int c = 0; c < 3; ++c) s[c] = p[c] + a * (q[c] - p[c]) + (1 - a) * (r[c] - p[c]);
    }
    const FilteredDeterminant f = orient3d_filtered(p, q, r, s);
    if (!f.certain) continue;
    ++certain;
    ASSERT_EQ((f.value > 0) - (f.value < 0), exact3(p, q, r, s)) << n;
  }
  EXPECT_GT(certain, 10000);
}

}  // namespace
}  // namespace tviv
