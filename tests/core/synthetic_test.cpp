#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tviv/core/error.hpp"
#include "tviv/core/synthetic.hpp"

namespace tviv {
namespace {

TEST(Synthetic, EveryFieldLoadsFiniteValuesOfTheGridSize) {
  for (const SyntheticInfo& info : synthetic_fields()) {
    SyntheticOptions o;
    if (info.name.rfind("tet-", 0) == 0) o.tet_max_volume = 0.01;  // keep the test quick
    const TimeSeries s = make_synthetic_series(info.name, o);
    ASSERT_GE(s.step_count(), 2u) << info.name;
    for (std::size_t k = 0; k < s.step_count(); ++k) {
      const auto v = s.values(k);  // checks length and finiteness
      EXPECT_EQ(v.size(), static_cast<std::size_t>(node_count(s.grid()))) << info.name;
    }
  }
}

TEST(Synthetic, RampIsThePapersTestFunction) {
  const TimeSeries s = make_synthetic_series("ramp");
  const Index3 dims = grid_dims(s.grid());
  EXPECT_EQ(dims, (Index3{20, 10, 10}));
  ASSERT_EQ(s.step_count(), 2u);
  const auto v1 = s.values(1);
  // f = x + 4t at node (7, 3, 2), t = 1.
  EXPECT_DOUBLE_EQ(v1[structured_node(dims, 7, 3, 2)], 7.0 + 4.0);
}

TEST(Synthetic, LinearFieldMatchesItsCoefficients) {
  SyntheticOptions o;
  o.linear = {2.0, -1.0, 0.5, 3.0};
  o.dims = {5, 5, 5};
  o.time_step = 0.5;
  const TimeSeries s = make_synthetic_series("linear", o);
  const auto v = s.values(1);
  const Vec3 p = node_position(s.grid(), 17);
  EXPECT_NEAR(v[17], 2.0 * p[0] - p[1] + 0.5 * p[2] + 3.0 * 0.5, 1e-15);
}

TEST(Synthetic, ConstantPlateIsConstant) {
  SyntheticOptions o;
  o.plate_value = 3.25;
  const auto v = make_synthetic_series("constant-plate", o).values(1);
  EXPECT_TRUE(std::all_of(v.begin(), v.end(), [](double x) { return x == 3.25; }));
}

TEST(Synthetic, BlobsAppearAndVanish) {
  SyntheticOptions o;
  o.steps = 6;
  const TimeSeries s = make_synthetic_series("blobs", o);
  auto count_above = [&](std::size_t k) {
    const auto v = s.values(k);
    return std::count_if(v.begin(), v.end(), [](double x) { return x > 30.0; });
  };
  // The two central blobs merge: the number of nodes above 30 changes over time.
  EXPECT_NE(count_above(0), count_above(5));
}

TEST(Synthetic, TaperedCylinderIsCurvilinearAndTapers) {
  const TimeSeries s = make_synthetic_series("tapered-cylinder");
  ASSERT_EQ(grid_kind(s.grid()), GridKind::Curvilinear);
  const auto& g = std::get<CurvilinearGrid>(s.grid());
  auto radius = [&](std::int64_t k) {
    const Vec3 p = g.points[structured_node(g.dims, 0, 0, k)];
    return std::hypot(p[0], p[1]);
  };
  EXPECT_NEAR(radius(0), 0.5, 1e-12);
  EXPECT_NEAR(radius(g.dims[2] - 1), 0.3, 1e-12);
}

double tet_volume(const TetrahedralGrid& g, const std::array<std::int64_t, 4>& t) {
  const Vec3 &a = g.points[t[0]], &b = g.points[t[1]], &c = g.points[t[2]], &d = g.points[t[3]];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
          u[2] * (v[0] * w[1] - v[1] * w[0])) / 6.0;
}

TEST(Synthetic, TetGenBoxFillsTheUnitCubeWithPositiveTets) {
  const TetrahedralGrid g = tetgen_mesh("box", 0.002);
  ASSERT_GT(g.tets.size(), 400u);
  double total = 0;
  for (const auto& t : g.tets) {
    const double v = tet_volume(g, t);
    EXPECT_GT(v, 0.0);
    total += v;
  }
  // The cube's volume is 1; the sum of ~1000 rounded volumes agrees to far better than 1e-12.
  EXPECT_NEAR(total, 1.0, 1e-12);
}

TEST(Synthetic, TetGenSphereVolumeIsBelowTheBallsAndClose) {
  const TetrahedralGrid g = tetgen_mesh("sphere", 0.01);
  double total = 0;
  for (const auto& t : g.tets) total += tet_volume(g, t);
  const double ball = 4.0 / 3.0 * std::numbers::pi;
  EXPECT_LT(total, ball);         // an inscribed polyhedron
  EXPECT_GT(total, 0.95 * ball);  // 320 facets on the sphere lose under 5 % of the volume
}

TEST(Synthetic, UnknownNamesAndBadOptionsAreInputErrors) {
  EXPECT_THROW(make_synthetic_series("no-such-field"), InputError);
  SyntheticOptions o;
  o.dims = {1, 4, 4};
  EXPECT_THROW(make_synthetic_series("linear", o), InputError);
  o = {};
  o.time_step = -1;
  EXPECT_THROW(make_synthetic_series("linear", o), InputError);
  EXPECT_THROW(tetgen_mesh("torus", 0.1), InputError);
}

}  // namespace
}  // namespace tviv
