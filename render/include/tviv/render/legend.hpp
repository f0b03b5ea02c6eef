#pragma once
// The time colour legend: a bar along the bottom of a display image that says which colour is
// which time. Column by column the bar shows the colour map's hue at the time the column stands
// for (the map's colour divided by its largest channel: the colour a region of that time shows
// where it is thick, since the tone map 1 - exp(-D c) saturates every channel c > 0; a thin
// region shows a darker shade of it), with a white tick and the time written under it at each
// step (labels that would overlap a neighbour's are left out; the first and last never are).
// Drawn on the CPU after the frame, over a black backing box, in a 5 x 7 bitmap font scaled
// with the image: deterministic, and the same for the projected-tetrahedra and reference images.
#include <array>

#include "tviv/render/draw_list.hpp"
#include "tviv/render/image.hpp"

namespace tviv::render {

// Where the legend goes in a width x height image (pixel rows counted from the top): the bar's
// columns [bar_x0, bar_x1) and rows [bar_y0, bar_y1), the labels' rows [text_y0, text_y1), and
// the black box behind all of it [box_x0, box_x1) x [box_y0, box_y1).
struct LegendLayout {
  int unit = 1;  // pixels per font pixel
  int bar_x0 = 0, bar_x1 = 0, bar_y0 = 0, bar_y1 = 0;
  int text_y0 = 0, text_y1 = 0;
  int box_x0 = 0, box_x1 = 0, box_y0 = 0, box_y1 = 0;
};

// The smallest image a legend fits in.
inline constexpr int kLegendMinWidth = 48, kLegendMinHeight = 24;

// The layout for an image of that size (at least kLegendMinWidth x kLegendMinHeight).
LegendLayout legend_layout(int width, int height);

// The time bar column x (bar_x0 <= x < bar_x1) stands for: its centre mapped linearly from the
// bar onto [first time, last time] of the map.
double legend_time(const LegendLayout& layout, const ColorMap& map, int x);

// The hue the legend shows for time t: map.at(t) divided by its largest channel.
std::array<float, 3> legend_hue(const ColorMap& map, double t);

// Draws the legend of `map` (its times are the steps) into `display` (RGB in [0, 1], alpha set
// to 1 where drawn). std::invalid_argument if the image is smaller than the minimum.
void draw_time_legend(ImageF& display, const ColorMap& map);

}  // namespace tviv::render
