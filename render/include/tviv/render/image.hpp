#pragma once
// Float images, the tone map that turns optical depth into display colour, PNG output and the
// metrics that compare a renderer against the reference integrator.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tviv::render {

// Row 0 is the TOP row (as written to PNG). Four float channels per pixel.
struct ImageF {
  int width = 0, height = 0;
  std::vector<float> data;  // width * height * 4

  ImageF() = default;
  ImageF(int w, int h) : width(w), height(h), data(std::size_t(w) * h * 4, 0.0f) {}
  float* pixel(int x, int y) { return &data[(std::size_t(y) * width + x) * 4]; }
  const float* pixel(int x, int y) const { return &data[(std::size_t(y) * width + x) * 4]; }
  std::size_t pixel_count() const { return std::size_t(width) * height; }
};

// A "depth image" holds, per pixel, the optical depths (D_r, D_g, D_b, D): D is the integral of
// tau x dt along the ray, D_c the same weighted by channel c of the transfer colour.
//
// The tone map (documented, used for every PNG): display channel c = 1 - exp(-D_c), opacity
// = 1 - exp(-D), on a black background. Additive colours then mix like the paper's figures:
// green + red gives yellow, blue + green + red gives white.
ImageF tone_map(const ImageF& depth);

// A layer with one constant colour k (volumetric boundaries): premultiplied colour k (1 - e^-D),
// alpha 1 - e^-D (emission-absorption with a constant colour is order-independent).
ImageF tone_map_constant(const ImageF& depth, const float colour[3]);

// Porter-Duff "over": layers[0] is the highest priority (front), composited in order.
ImageF composite_over(const std::vector<ImageF>& layers_front_to_back);

// PNG through libpng, written atomically: RGB, 8 bits per channel (round(255 clamp(v,0,1))) or
// 16 bits (round(65535 clamp(v,0,1))). Channels 0-2 of a display image are written.
void write_png(const std::filesystem::path& file, const ImageF& display, int bits = 8);
// Reads an 8- or 16-bit RGB/RGBA PNG written by write_png into [0,1] floats (alpha = 1 if absent).
ImageF read_png(const std::filesystem::path& file);

struct ImageMetrics {
  double max_abs = 0;      // over the compared channel(s)
  double rmse = 0;
  double psnr_db = 0;      // 20 log10(peak / rmse), peak = 1 (display values); inf if identical
  int worst_x = -1, worst_y = -1;
  std::size_t pixels = 0;
};

// Compares channel `channel` (0..3), or all four when channel < 0.
ImageMetrics compare_images(const ImageF& a, const ImageF& b, int channel = -1);

// |a - b| per channel, alpha set to 1, scaled by `gain` for viewing.
ImageF difference_image(const ImageF& a, const ImageF& b, float gain = 1.0f);

// Relative standard deviation (std / mean) of channel `channel` over the pixel rectangle
// [x0, x1) x [y0, y1).
double relative_std_dev(const ImageF& image, int channel, int x0, int y0, int x1, int y1);

}  // namespace tviv::render
