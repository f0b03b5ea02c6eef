#include "gl/moments.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>

namespace tviv::render::gl {

int moment_pieces(const DrawList& list) {
  if (list.compositing != Compositing::additive || !list.surfaces.empty() || list.volumes.empty())
    return 0;
  const ColorMap& map = list.volumes.front().colours;
  for (const VolumeItem& item : list.volumes)
    if (item.colours.times != map.times || item.colours.colours != map.colours) return 0;
  const std::size_t knots = map.colours.size();
  if (knots == 1) return 1;  // constant colour
  if (knots > 3 || map.times.size() != knots) return 0;
  for (std::size_t i = 0; i + 1 < knots; ++i)
    if (!(map.times[i] < map.times[i + 1])) return 0;
  for (const VolumeItem& item : list.volumes) {
    const auto [lo, hi] = std::minmax_element(item.mesh->t.begin(), item.mesh->t.end());
    if (lo != item.mesh->t.end() && (*lo < map.times.front() || *hi > map.times.back())) return 0;
  }
  return int(knots) - 1;
}

void piece_coefficients(const ColorMap& map, int piece, float a[3], float b[3]) {
  for (int c = 0; c < 3; ++c) {
    if (map.colours.size() == 1) {
      a[c] = map.colours[0][c], b[c] = 0;
      continue;
    }
    const double t0 = map.times[piece], t1 = map.times[piece + 1];
    const double c0 = map.colours[piece][c], c1 = map.colours[piece + 1][c];
    const double slope = (c1 - c0) / (t1 - t0);
    a[c] = float(c0 - slope * t0), b[c] = float(slope);
  }
}

void resolve_moments(const std::vector<float>& readback, int width, int height, int pieces,
                     const ColorMap& map, ImageF& image) {
  const int channels = pieces == 1 ? 2 : 4;
  const std::size_t in_row = std::size_t(width) * channels, out_row = std::size_t(width) * 4;
  float a[2][3], b[2][3];
  for (int j = 0; j < pieces; ++j) piece_coefficients(map, j, a[j], b[j]);
  tbb::parallel_for(0, height, [&](int y) {
    const float* in = &readback[std::size_t(y) * in_row];
    float* out = &image.data[std::size_t(height - 1 - y) * out_row];
    for (int x = 0; x < width; ++x, in += channels, out += 4) {
      float D = 0, rgb[3] = {0, 0, 0};
      for (int j = 0; j < pieces; ++j) {
        const float m0 = in[2 * j], m1 = in[2 * j + 1];
        D += m0;
        for (int c = 0; c < 3; ++c) rgb[c] += a[j][c] * m0 + b[j][c] * m1;
      }
      out[0] = rgb[0], out[1] = rgb[1], out[2] = rgb[2], out[3] = D;
    }
  });
}

}  // namespace tviv::render::gl
