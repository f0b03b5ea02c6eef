// The whole-run preview (geometry/preview.hpp): the per-segment closed form against brute-force
// sampling, and the preview's mass (integral of dt dV) against the exact 4-volume where the
// nodes' durations are linear over every cell, on a regular and a tetrahedral grid; where they
// are not, the two differ (the preview is approximate, and the test can tell).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/geometry/preview.hpp"
#include "volume_fixtures.hpp"

namespace tviv {
namespace {

TEST(Preview, SegmentStayMatchesSampling) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-2, 2);
  constexpr int kSamples = 200000;
  for (int trial = 0; trial < 200; ++trial) {
    const double f0 = u(rng), f1 = trial % 10 == 0 ? f0 : u(rng);
    double alpha = u(rng), beta = u(rng);
    if (alpha > beta) std::swap(alpha, beta);
    const double t0 = 1.5, t1 = 2.25;
    const SegmentStay s = segment_stay(f0, f1, t0, t1, alpha, beta);
    double duration = 0, moment = 0;
    const double h = (t1 - t0) / kSamples;
    for (int i = 0; i < kSamples; ++i) {
      const double sp = (i + 0.5) / kSamples, t = t0 + (t1 - t0) * sp;
      const double f = f0 + (f1 - f0) * sp;
      if (alpha <= f && f <= beta) duration += h, moment += h * t;
    }
    // Each of the stay's two ends misclassifies at most one sample interval.
    EXPECT_NEAR(s.duration, duration, 2 * h) << trial;
    EXPECT_NEAR(s.moment, moment, 2 * h * t1) << trial;
  }
}

double mass(const ThickTetMesh& m) {
  double total = 0;
  for (const auto& t : m.tets) {
    const auto& a = m.points[t[0]];
    std::array<std::array<double, 3>, 3> e;
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) e[k][c] = m.points[t[k + 1]][c] - a[c];
    const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                       e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                       e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
    EXPECT_GT(det, 0);  // positively oriented
    total += det / 6 * 0.25 * (m.dt[t[0]] + m.dt[t[1]] + m.dt[t[2]] + m.dt[t[3]]);
  }
  return total;
}

// f = x - 1 + t on the unit cube over t in [0, 1]: f >= 0 from t = 1 - x on, so a node's
// duration in [0, 10] is x, linear in space; the preview is then exact: its mass equals the
// 4-volume, 1/2 in closed form (and tviv's exact extraction's).
TEST(Preview, ExactWhereTheDurationIsLinearOverTheCells) {
  auto field = [](const Vec3& p, double t) { return p[0] - 1 + t; };
  const TimeSeries regular = test::series_of(test::box(9), {0.0, 0.5, 1.0}, field);
  const TimeSeries tets = test::series_of(tetgen_mesh("box", 0.01), {0.0, 0.5, 1.0}, field);
  for (const TimeSeries* s : {&regular, &tets}) {
    const TimeInInterval stay = time_in_interval(*s, 0.0, 10.0);
    const ThickTetMesh m = preview_volume(s->grid(), stay);
    ASSERT_GT(m.tets.size(), 100u);
    const double extracted = total_volume4(extract_series(*s, 0.0, 10.0));
    // Sums of ~1e4 terms of size ~1e-4: rounding far below 1e-12.
    EXPECT_NEAR(mass(m), 0.5, 1e-12);
    EXPECT_NEAR(extracted, 0.5, 1e-12);
  }
}

// Where the duration is not linear (a blob that comes and goes), the preview differs from the
// exact 4-volume by more than rounding: it is an approximation, as it says.
TEST(Preview, ApproximateWhereTheDurationIsNotLinear) {
  const TimeSeries s = test::series_of(test::box(9), {0.0, 0.5, 1.0}, [](const Vec3& p, double t) {
    return std::exp(-8 * ((p[0] - t) * (p[0] - t) + (p[1] - 0.5) * (p[1] - 0.5)));
  });
  const double preview = mass(preview_volume(s.grid(), time_in_interval(s, 0.5, 2.0)));
  const double exact = total_volume4(extract_series(s, 0.5, 2.0));
  EXPECT_GT(exact, 0.01);
  EXPECT_GT(std::abs(preview - exact), 1e-6 * exact);
  EXPECT_LT(std::abs(preview - exact), 0.2 * exact);  // but close: a preview, not noise
}

}  // namespace
}  // namespace tviv
