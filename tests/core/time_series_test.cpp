#include <gtest/gtest.h>

#include <cmath>

#include "tviv/core/error.hpp"
#include "tviv/core/time_series.hpp"

namespace tviv {
namespace {

RegularGrid tiny_grid() {
  RegularGrid g;
  g.dims = {2, 2, 1};
  return g;
}

TEST(TimeSeries, NonIncreasingTimesRejected) {
  EXPECT_THROW(make_in_memory_series(tiny_grid(), {0.0, 0.0}, {{1, 2, 3, 4}, {1, 2, 3, 4}}, "f"),
               InputError);
  EXPECT_THROW(make_in_memory_series(tiny_grid(), {1.0, 0.5}, {{1, 2, 3, 4}, {1, 2, 3, 4}}, "f"),
               InputError);
  EXPECT_NO_THROW(
      make_in_memory_series(tiny_grid(), {0.0, 0.25}, {{1, 2, 3, 4}, {1, 2, 3, 4}}, "f"));
}

TEST(TimeSeries, LengthMismatchAndNaNRejectedOnLoad) {
  const TimeSeries short_step =
      make_in_memory_series(tiny_grid(), {0.0, 1.0}, {{1, 2, 3, 4}, {1, 2, 3}}, "f");
  EXPECT_NO_THROW(short_step.values(0));
  EXPECT_THROW(short_step.values(1), InputError);
  const TimeSeries nan_step =
      make_in_memory_series(tiny_grid(), {0.0}, {{1, NAN, 3, 4}}, "f");
  try {
    nan_step.values(0);
    FAIL() << "NaN accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos) << e.what();
  }
}

TEST(TimeSeries, SliceKeepsTimesAndRejectsBadRanges) {
  const TimeSeries s = make_in_memory_series(
      tiny_grid(), {0.0, 1.0, 3.0}, {{0, 0, 0, 0}, {1, 1, 1, 1}, {3, 3, 3, 3}}, "f");
  const TimeSeries tail = s.slice(1, 2);
  ASSERT_EQ(tail.step_count(), 2u);
  EXPECT_EQ(tail.time(0), 1.0);
  EXPECT_EQ(tail.values(1)[0], 3.0);
  EXPECT_THROW(s.slice(2, 3), InputError);
  EXPECT_THROW(s.slice(2, 1), InputError);
}

}  // namespace
}  // namespace tviv
