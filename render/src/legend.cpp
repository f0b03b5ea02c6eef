#include "tviv/render/legend.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace tviv::render {

namespace {

// A 5 x 7 bitmap font of what a time label needs ('#' = ink), drawn by code so that the legend
// needs no font library and is the same on every machine.
struct Glyph {
  char c;
  const char* rows[7];
};
constexpr Glyph kFont[] = {
    {'0', {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."}},
    {'1', {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'2', {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"}},
    {'3', {"#####", "...#.", "..#..", "...#.", "....#", "#...#", ".###."}},
    {'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."}},
    {'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."}},
    {'6', {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."}},
    {'7', {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."}},
    {'8', {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."}},
    {'9', {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."}},
    {'.', {".....", ".....", ".....", ".....", ".....", ".##..", ".##.."}},
    {'-', {".....", ".....", ".....", "#####", ".....", ".....", "....."}},
    {'+', {".....", "..#..", "..#..", "#####", "..#..", "..#..", "....."}},
    {'e', {".....", ".....", ".###.", "#...#", "#####", "#....", ".###."}},
    {'t', {".#...", ".#...", "###..", ".#...", ".#...", ".#..#", "..##."}},
};
constexpr int kGlyphWidth = 5, kGlyphHeight = 7, kAdvance = 6;

const Glyph* glyph(char c) {
  for (const Glyph& g : kFont)
    if (g.c == c) return &g;
  return nullptr;  // drawn as a space
}

int text_width(const std::string& text, int unit) {
  return text.empty() ? 0 : (int(text.size()) * kAdvance - 1) * unit;
}

void set_pixel(ImageF& image, int x, int y, const std::array<float, 3>& c) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
  float* p = image.pixel(x, y);
  p[0] = c[0], p[1] = c[1], p[2] = c[2], p[3] = 1.0f;
}

void fill(ImageF& image, int x0, int y0, int x1, int y1, const std::array<float, 3>& c) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) set_pixel(image, x, y, c);
}

void draw_text(ImageF& image, const std::string& text, int x, int y, int unit) {
  const std::array<float, 3> white{1, 1, 1};
  for (std::size_t i = 0; i < text.size(); ++i) {
    const Glyph* g = glyph(text[i]);
    if (!g) continue;
    const int gx = x + int(i) * kAdvance * unit;
    for (int r = 0; r < kGlyphHeight; ++r)
      for (int c = 0; c < kGlyphWidth; ++c)
        if (g->rows[r][c] == '#') fill(image, gx + c * unit, y + r * unit, gx + (c + 1) * unit, y + (r + 1) * unit, white);
  }
}

std::string time_label(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", t);
  return buf;
}

}  // namespace

LegendLayout legend_layout(int width, int height) {
  if (width < kLegendMinWidth || height < kLegendMinHeight)
    throw std::invalid_argument("legend_layout: image smaller than the legend's minimum");
  LegendLayout l;
  l.unit = std::max(1, std::min(width, height) / 256);
  const int u = l.unit;
  // From the bottom up: a margin, the labels, a gap holding the ticks, the bar, a margin.
  l.box_x0 = 0, l.box_x1 = width, l.box_y1 = height;
  l.text_y1 = height - 2 * u;
  l.text_y0 = l.text_y1 - kGlyphHeight * u;
  l.bar_y1 = l.text_y0 - 3 * u;
  l.bar_y0 = l.bar_y1 - 6 * u;
  l.box_y0 = l.bar_y0 - 2 * u;
  l.bar_x0 = width / 8;
  l.bar_x1 = width - width / 8;
  return l;
}

double legend_time(const LegendLayout& l, const ColorMap& map, int x) {
  if (map.times.empty()) return 0.0;
  const double t0 = map.times.front(), t1 = map.times.back();
  const double u = (double(x - l.bar_x0) + 0.5) / double(l.bar_x1 - l.bar_x0);
  return t0 + u * (t1 - t0);
}

std::array<float, 3> legend_hue(const ColorMap& map, double t) {
  const std::array<double, 3> c = map.at(t);
  const double peak = std::max({c[0], c[1], c[2]});
  if (!(peak > 0)) return {0, 0, 0};
  return {float(c[0] / peak), float(c[1] / peak), float(c[2] / peak)};
}

void draw_time_legend(ImageF& display, const ColorMap& map) {
  const LegendLayout l = legend_layout(display.width, display.height);
  const int u = l.unit;
  fill(display, l.box_x0, l.box_y0, l.box_x1, l.box_y1, {0, 0, 0});
  for (int x = l.bar_x0; x < l.bar_x1; ++x)
    fill(display, x, l.bar_y0, x + 1, l.bar_y1, legend_hue(map, legend_time(l, map, x)));
  // "t" before the bar, where there is room.
  const int caption_x = l.bar_x0 - (kAdvance + 2) * u;
  if (caption_x >= 0) draw_text(display, "t", caption_x, l.bar_y0 + (6 - kGlyphHeight) * u / 2, u);
  if (map.times.empty()) return;
  const double t0 = map.times.front(), t1 = map.times.back();
  auto tick_x = [&](double t) {
    const double f = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
    const int x = l.bar_x0 + int(std::lround(f * double(l.bar_x1 - l.bar_x0)));
    return std::clamp(x, l.bar_x0, l.bar_x1 - u);
  };
  const std::array<float, 3> white{1, 1, 1};
  for (double t : map.times) fill(display, tick_x(t), l.bar_y1, tick_x(t) + u, l.bar_y1 + 2 * u, white);
  // Labels: the ends first, then the steps between where they do not touch a drawn one.
  std::vector<std::size_t> order;
  order.push_back(0);
  if (map.times.size() > 1) order.push_back(map.times.size() - 1);
  for (std::size_t k = 1; k + 1 < map.times.size(); ++k) order.push_back(k);
  std::vector<std::pair<int, int>> drawn;  // [x0, x1) of each label drawn
  for (std::size_t k : order) {
    const std::string text = time_label(map.times[k]);
    const int w = text_width(text, u);
    const int x = std::clamp(tick_x(map.times[k]) + u / 2 - w / 2, 0, std::max(0, display.width - w));
    bool clear = true;
    for (const auto& [a, b] : drawn) clear = clear && (x + w + 2 * u <= a || b + 2 * u <= x);
    if (!clear) continue;
    drawn.push_back({x, x + w});
    draw_text(display, text, x, l.text_y0, u);
  }
}

}  // namespace tviv::render
