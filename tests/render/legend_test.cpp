// The time colour legend (render/legend.hpp) on its own: where it goes, which colours it shows
// for the paper's schemes, and that it touches nothing outside its box.
#include <gtest/gtest.h>

#include <stdexcept>

#include "tviv/render/draw_list.hpp"
#include "tviv/render/image.hpp"
#include "tviv/render/legend.hpp"

namespace tviv::render {
namespace {

// Eight steps take the paper's blue -> green -> red with the end colours doubled (so that a
// region present throughout sums to white): the legend shows their hue, pure blue at the first
// step, pure green halfway, pure red at the last, not the doubled values.
TEST(Legend, ShowsThePapersHuesAtTheSteps) {
  const ColorMap map = ColorMap::paper({1, 2, 3, 4, 5, 6, 7, 8});
  const auto first = legend_hue(map, 1), middle = legend_hue(map, 4.5), last = legend_hue(map, 8);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(first[c], c == 2 ? 1.0f : 0.0f);
    EXPECT_EQ(last[c], c == 0 ? 1.0f : 0.0f);
  }
  EXPECT_EQ(middle[1], 1.0f);  // green is the brightest channel halfway
  EXPECT_LT(middle[0], 0.2f);
  EXPECT_LT(middle[2], 0.2f);
}

// The bar's end columns stand for times within half a column of the first and last step.
TEST(Legend, BarSpansTheTimes) {
  const ColorMap map = ColorMap::paper({0, 10});
  const LegendLayout l = legend_layout(200, 100);
  const double column = 10.0 / double(l.bar_x1 - l.bar_x0);
  EXPECT_NEAR(legend_time(l, map, l.bar_x0), 0.0, 0.5 * column + 1e-12);
  EXPECT_NEAR(legend_time(l, map, l.bar_x1 - 1), 10.0, 0.5 * column + 1e-12);
  EXPECT_LT(l.box_y0, l.bar_y0);
  EXPECT_LE(l.text_y1, 100);
}

TEST(Legend, DrawsOnlyInsideItsBox) {
  ImageF img(120, 80);
  for (float& v : img.data) v = 0.25f;
  draw_time_legend(img, ColorMap::paper({0, 1, 2}));
  const LegendLayout l = legend_layout(120, 80);
  std::size_t changed_outside = 0, black_inside = 0;
  for (int y = 0; y < 80; ++y)
    for (int x = 0; x < 120; ++x) {
      const bool inside = x >= l.box_x0 && x < l.box_x1 && y >= l.box_y0 && y < l.box_y1;
      const float* p = img.pixel(x, y);
      if (!inside) changed_outside += p[0] != 0.25f || p[1] != 0.25f || p[2] != 0.25f;
      else black_inside += p[0] == 0 && p[1] == 0 && p[2] == 0;
    }
  EXPECT_EQ(changed_outside, 0u);
  EXPECT_GT(black_inside, 0u) << "the backing box";
}

TEST(Legend, RefusesAnImageTooSmall) {
  ImageF img(kLegendMinWidth - 1, kLegendMinHeight);
  EXPECT_THROW(draw_time_legend(img, ColorMap::paper({0, 1})), std::invalid_argument);
}

}  // namespace
}  // namespace tviv::render
