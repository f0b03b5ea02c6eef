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
