#include <gtest/gtest.h>

#include "test_support.hpp"
#include "tviv/core/derived_series.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"

namespace tviv {
namespace {

RegularGrid grid_2x2x2() {
  RegularGrid g;
  g.dims = {2, 2, 2};
  return g;
}

TEST(DerivedSeries, ScaledInTimeMultipliesEachStep) {
  const TimeSeries steady =
      make_in_memory_series(grid_2x2x2(), {0.0}, {{1, 2, 3, 4, 5, 6, 7, 8}}, "f");
  const TimeSeries s = scaled_in_time(steady, 3, 0.5, 2.0);
  ASSERT_EQ(s.step_count(), 3u);
  EXPECT_EQ(s.time(2), 4.0);
  EXPECT_DOUBLE_EQ(s.values(2)[3], 4.0 * (1 + 0.5 * 4.0));
  EXPECT_DOUBLE_EQ(s.values(0)[7], 8.0);
}

TEST(DerivedSeries, ScaledInTimeNeedsOneSteadyStep) {
  const TimeSeries two = make_in_memory_series(grid_2x2x2(), {0.0, 1.0},
                                               {std::vector<double>(8, 1.0), std::vector<double>(8, 2.0)}, "f");
  EXPECT_THROW(scaled_in_time(two, 2, 0.1), InputError);
}

TEST(DerivedSeries, VariablesAsStepsTakesArraysByName) {
  test::TempDir dir;
  Dataset d;
  d.grid = grid_2x2x2();
  d.point_arrays = {{"a", 1, {0, 1, 2, 3, 4, 5, 6, 7}}, {"b", 1, {7, 6, 5, 4, 3, 2, 1, 0}}};
  const auto file = dir / "two.vti";
  write_dataset(file, d);
  const TimeSeries s = variables_as_steps(file.string(), {"a", "b"});
  ASSERT_EQ(s.step_count(), 2u);
  EXPECT_EQ(s.values(0)[1], 1.0);
  EXPECT_EQ(s.values(1)[1], 6.0);
  EXPECT_THROW(variables_as_steps(file.string(), {"a", "nope"}), InputError);
}

}  // namespace
}  // namespace tviv

namespace tviv {
namespace {

TEST(DerivedSeries, TrilinearSamplingReproducesALinearField) {
  RegularGrid g;
  g.dims = {4, 5, 3};
  g.origin = {1, -1, 0};
  g.spacing = {0.5, 0.25, 2};
  std::vector<double> v(static_cast<std::size_t>(node_count(Grid(g))));
  auto f = [](const Vec3& p) { return 3 * p[0] - 2 * p[1] + 0.5 * p[2] + 1; };
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = f(node_position(Grid(g), std::int64_t(i)));
  for (const Vec3& p : {Vec3{1.3, -0.6, 1.7}, Vec3{2.5, 0.0, 4.0}, Vec3{1.0, -1.0, 0.0}})
    EXPECT_NEAR(sample_trilinear(g, v, p), f(p), 1e-12);  // trilinear is exact on linear fields
}

TEST(DerivedSeries, TetgenResamplingKeepsStepsAndFillsTheBox) {
  RegularGrid g;
  g.dims = {3, 3, 3};
  g.spacing = {2, 2, 2};
  std::vector<double> a(27), b(27);
  for (int i = 0; i < 27; ++i) {
    const Vec3 p = node_position(Grid(g), i);
    a[i] = p[0];
    b[i] = p[0] + p[2];
  }
  const TimeSeries s = sample_on_tetgen_mesh(make_in_memory_series(g, {0.0, 1.0}, {a, b}, "f"),
                                             "box", 0.01);
  ASSERT_EQ(grid_kind(s.grid()), GridKind::Tetrahedral);
  ASSERT_EQ(s.step_count(), 2u);
  const auto bounds = grid_bounds(s.grid());
  EXPECT_DOUBLE_EQ(bounds[1][0], 4.0);
  const auto& mesh = std::get<TetrahedralGrid>(s.grid());
  const auto v = s.values(1);
  for (std::size_t i = 0; i < v.size(); ++i)
    EXPECT_NEAR(v[i], mesh.points[i][0] + mesh.points[i][2], 1e-12);
}

}  // namespace
}  // namespace tviv
