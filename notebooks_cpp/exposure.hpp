#pragma once
// Readable figures: the extinction tau a notebook picks for a volume, stated in its report.
// The optical depth D of every pixel is linear in tau, so one render at a trial tau gives the
// tau at which a chosen quantile of the covered pixels reaches a chosen depth. Notebooks use it
// instead of the renderer's automatic rule (a fixed depth across the grid's box), which leaves
// thin volumes such as the viscous-fingers layer at steps 1-2 nearly black.
#include <algorithm>
#include <vector>

#include "tviv/render/camera.hpp"
#include "tviv/render/draw_list.hpp"
#include "tviv/render/gl_renderer.hpp"

namespace tviv::notebook {

// The depth the `quantile` of covered pixels reaches: 2.5 gives display values up to
// 1 - e^-2.5 = 0.92 on the densest 5 %, the rest spread below.
struct Exposure {
  double quantile = 0.95;
  double depth = 2.5;
};

// tau for volume `item` of `list` (all other volumes keep theirs) seen through `camera`.
// Returns the trial tau unchanged when nothing is covered.
inline double exposure_tau(render::GlRenderer& gl, render::DrawList list, const render::Camera& camera,
                           std::size_t item = 0, Exposure exposure = {}) {
  const double trial = list.volumes.at(item).tau;
  const render::ImageF depth = gl.render(list, camera);
  std::vector<float> covered;
  for (std::size_t p = 0; p < depth.pixel_count(); ++p)
    if (depth.data[4 * p + 3] > 0.0f) covered.push_back(depth.data[4 * p + 3]);
  if (covered.empty()) return trial;
  const std::size_t k = std::min(covered.size() - 1, std::size_t(exposure.quantile * double(covered.size())));
  std::nth_element(covered.begin(), covered.begin() + std::ptrdiff_t(k), covered.end());
  const double at_quantile = covered[k];
  return at_quantile > 0 ? trial * exposure.depth / at_quantile : trial;
}

}  // namespace tviv::notebook
