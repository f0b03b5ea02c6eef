#include "tviv/render/image.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"

namespace tviv::render {

ImageF tone_map(const ImageF& depth) {
  ImageF out(depth.width, depth.height);
  for (std::size_t i = 0; i < depth.data.size(); ++i)
    out.data[i] = 1.0f - std::exp(-std::max(0.0f, depth.data[i]));
  return out;
}

ImageF tone_map_constant(const ImageF& depth, const float colour[3]) {
  ImageF out(depth.width, depth.height);
  for (std::size_t p = 0; p < depth.pixel_count(); ++p) {
    const float a = 1.0f - std::exp(-std::max(0.0f, depth.data[p * 4 + 3]));
    for (int c = 0; c < 3; ++c) out.data[p * 4 + c] = colour[c] * a;
    out.data[p * 4 + 3] = a;
  }
  return out;
}

ImageF composite_over(const std::vector<ImageF>& layers) {
  if (layers.empty()) return {};
  ImageF out(layers[0].width, layers[0].height);
  for (const ImageF& layer : layers) {
    if (layer.width != out.width || layer.height != out.height)
      throw std::invalid_argument("composite_over: layers differ in size");
    // Front to back: out += (1 - out.alpha) * layer (premultiplied).
    for (std::size_t p = 0; p < out.pixel_count(); ++p) {
      const float keep = 1.0f - out.data[p * 4 + 3];
      for (int c = 0; c < 4; ++c) out.data[p * 4 + c] += keep * layer.data[p * 4 + c];
    }
  }
  return out;
}

namespace {
struct PngWriteState {
  std::ostream* out;
};
void png_write_to_stream(png_structp png, png_bytep data, png_size_t length) {
  auto* state = static_cast<PngWriteState*>(png_get_io_ptr(png));
  state->out->write(reinterpret_cast<const char*>(data), std::streamsize(length));
}
void png_flush_stream(png_structp png) {
  static_cast<PngWriteState*>(png_get_io_ptr(png))->out->flush();
}
void png_error_throw(png_structp, png_const_charp message) { throw std::runtime_error(message); }
void png_warning_ignore(png_structp, png_const_charp) {}
}  // namespace

void write_png(const std::filesystem::path& file, const ImageF& image, int bits) {
  if (bits != 8 && bits != 16) throw InputError(file.string(), "", "PNG bit depth must be 8 or 16");
  if (image.width <= 0 || image.height <= 0)
    throw InputError(file.string(), "", "image is empty");
  const int bytes = bits / 8;
  std::vector<unsigned char> rows(std::size_t(image.width) * image.height * 3 * bytes);
  const double scale = bits == 8 ? 255.0 : 65535.0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double v = std::clamp(double(image.pixel(x, y)[c]), 0.0, 1.0);
        const auto q = static_cast<unsigned>(std::lround(v * scale));
        unsigned char* dst = &rows[((std::size_t(y) * image.width + x) * 3 + c) * bytes];
        if (bytes == 1) {
          dst[0] = static_cast<unsigned char>(q);
        } else {  // PNG is big-endian
          dst[0] = static_cast<unsigned char>(q >> 8);
          dst[1] = static_cast<unsigned char>(q & 0xff);
        }
      }
  write_file_atomically(file, [&](std::ostream& out) {
    png_structp png =
        png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, png_error_throw, png_warning_ignore);
    png_infop info = png_create_info_struct(png);
    try {
      PngWriteState state{&out};
      png_set_write_fn(png, &state, png_write_to_stream, png_flush_stream);
      png_set_IHDR(png, info, image.width, image.height, bits, PNG_COLOR_TYPE_RGB,
                   PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
      png_write_info(png, info);
      for (int y = 0; y < image.height; ++y)
        png_write_row(png, &rows[std::size_t(y) * image.width * 3 * bytes]);
      png_write_end(png, nullptr);
    } catch (const std::exception& e) {
      png_destroy_write_struct(&png, &info);
      throw InputError(file.string(), "", std::string("PNG write failed: ") + e.what());
    }
    png_destroy_write_struct(&png, &info);
  });
}

ImageF read_png(const std::filesystem::path& file) {
  FILE* fp = std::fopen(file.string().c_str(), "rb");
  if (!fp) throw InputError(file.string(), "", "cannot open PNG");
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, png_error_throw, png_warning_ignore);
  png_infop info = png_create_info_struct(png);
  ImageF image;
  try {
    png_init_io(png, fp);
    png_read_info(png, info);
    const int w = int(png_get_image_width(png, info)), h = int(png_get_image_height(png, info));
    const int bits = png_get_bit_depth(png, info);
    const int type = png_get_color_type(png, info);
    if (type != PNG_COLOR_TYPE_RGB && type != PNG_COLOR_TYPE_RGBA)
      throw std::runtime_error("only RGB/RGBA PNGs are read");
    if (bits != 8 && bits != 16) throw std::runtime_error("only 8/16-bit PNGs are read");
    const int channels = type == PNG_COLOR_TYPE_RGBA ? 4 : 3, bytes = bits / 8;
    std::vector<unsigned char> row(std::size_t(w) * channels * bytes);
    image = ImageF(w, h);
    const double scale = bits == 8 ? 255.0 : 65535.0;
    for (int y = 0; y < h; ++y) {
      png_read_row(png, row.data(), nullptr);
      for (int x = 0; x < w; ++x) {
        float* px = image.pixel(x, y);
        px[3] = 1.0f;
        for (int c = 0; c < channels; ++c) {
          const unsigned char* s = &row[(std::size_t(x) * channels + c) * bytes];
          const unsigned v = bytes == 1 ? s[0] : (unsigned(s[0]) << 8 | s[1]);
          px[c] = float(v / scale);
        }
      }
    }
  } catch (const std::exception& e) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(fp);
    throw InputError(file.string(), "", std::string("cannot read PNG: ") + e.what());
  }
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(fp);
  return image;
}

ImageMetrics compare_images(const ImageF& a, const ImageF& b, int channel) {
  if (a.width != b.width || a.height != b.height)
    throw std::invalid_argument("compare_images: sizes differ");
  ImageMetrics m;
  double sum_sq = 0;
  std::size_t n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 4; ++c) {
        if (channel >= 0 && c != channel) continue;
        const double d = std::abs(double(a.pixel(x, y)[c]) - double(b.pixel(x, y)[c]));
        sum_sq += d * d;
        ++n;
        if (d > m.max_abs) {
          m.max_abs = d;
          m.worst_x = x;
          m.worst_y = y;
        }
      }
  m.pixels = a.pixel_count();
  m.rmse = n ? std::sqrt(sum_sq / double(n)) : 0.0;
  m.psnr_db = m.rmse > 0 ? 20.0 * std::log10(1.0 / m.rmse) : std::numeric_limits<double>::infinity();
  return m;
}

ImageF difference_image(const ImageF& a, const ImageF& b, float gain) {
  if (a.width != b.width || a.height != b.height)
    throw std::invalid_argument("difference_image: sizes differ");
  ImageF out(a.width, a.height);
  for (std::size_t p = 0; p < a.pixel_count(); ++p) {
    for (int c = 0; c < 3; ++c)
      out.data[p * 4 + c] = gain * std::abs(a.data[p * 4 + c] - b.data[p * 4 + c]);
    out.data[p * 4 + 3] = 1.0f;
  }
  return out;
}

double relative_std_dev(const ImageF& image, int channel, int x0, int y0, int x1, int y1) {
  double sum = 0, sum_sq = 0;
  std::size_t n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const double v = image.pixel(x, y)[channel];
      sum += v;
      sum_sq += v * v;
      ++n;
    }
  if (n == 0) return 0;
  const double mean = sum / double(n);
  const double var = std::max(0.0, sum_sq / double(n) - mean * mean);
  return mean != 0 ? std::sqrt(var) / std::abs(mean) : std::numeric_limits<double>::infinity();
}

}  // namespace tviv::render
