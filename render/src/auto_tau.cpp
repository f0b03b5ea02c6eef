#include "tviv/render/auto_tau.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "tviv/render/draw_list.hpp"
#include "tviv/render/reference.hpp"

namespace tviv::render {

double auto_tau(const ThickTetMesh& mesh, const Camera& camera, const AutoTauOptions& options) {
  Camera small = camera;
  const int longer = std::max(camera.width, camera.height);
  const double scale = double(std::max(8, options.estimate_pixels)) / double(longer);
  // Same view volume (the projection depends on the aspect ratio only), fewer pixels.
  small.width = std::max(1, int(std::lround(camera.width * scale)));
  small.height = std::max(1, int(std::lround(camera.height * scale)));
  DrawList list;
  list.volumes.push_back({&mesh, 1.0, ColorMap::constant({1, 1, 1})});
  list.variant = options.ignore_dt ? PtVariant::plain : PtVariant::exact;
  const ImageF depth = render_reference(list, small);
  std::vector<float> covered;
  for (std::size_t p = 0; p < depth.pixel_count(); ++p)
    if (depth.data[p * 4 + 3] > 0.0f) covered.push_back(depth.data[p * 4 + 3]);
  if (covered.empty()) return 0.0;
  const double q = std::clamp(options.percentile, 0.0, 1.0);
  const auto k = std::size_t(std::lround(q * double(covered.size() - 1)));
  std::nth_element(covered.begin(), covered.begin() + std::ptrdiff_t(k), covered.end());
  const double target = std::clamp(options.target_opacity, 1e-6, 1.0 - 1e-6);
  return -std::log(1.0 - target) / double(covered[k]);
}

}  // namespace tviv::render
