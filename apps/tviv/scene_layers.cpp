#include "scene_layers.hpp"

#include <algorithm>

namespace tviv::cli {

using namespace tviv::render;

std::vector<Layer> scene_layers(const Scene& scene) {
  std::vector<Layer> layers;
  for (VolumeBoundary b : scene.volumetric_boundaries) {
    // Priority by time (the paper brings the later step forward): end > start > iso surfaces.
    const int priority = b == VolumeBoundary::volume_end     ? 3
                         : b == VolumeBoundary::volume_start ? 2
                         : b == VolumeBoundary::iso_beta     ? 1
                                                             : 0;
    layers.push_back({b, priority});
  }
  return layers;
}

std::size_t layer_image_count(const Scene& scene, const std::vector<Layer>& layers) {
  if (layers.empty()) return 0;
  return scene.priority_sort ? layers.size() : 1;
}

std::size_t layer_image(const Scene& scene, std::size_t layer) {
  return scene.priority_sort ? layer : 0;
}

PtVariant layer_variant(const Scene& scene) {
  return scene.classification != PtClassification::cpu ? PtVariant::ray : PtVariant::plain;
}

DrawList layer_list(const Scene& scene, const Layer& layer, const ThickTetMesh& piece) {
  DrawList l;
  l.variant = layer_variant(scene);
  l.classification = scene.classification;
  l.volumes.push_back({&piece, 1.0, ColorMap::constant(scene.boundary_colours[int(layer.which)])});
  return l;
}

ImageF composite_layers(const Scene& scene, const std::vector<Layer>& layers,
                        const std::vector<ImageF>& depths) {
  if (!scene.priority_sort) return tone_map(depths.at(0));
  std::vector<std::size_t> order(layers.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return layers[a].priority > layers[b].priority;
  });
  std::vector<ImageF> displays;
  for (std::size_t i : order)
    displays.push_back(tone_map_constant(depths.at(i), scene.boundary_colours[int(layers[i].which)].data()));
  return composite_over(displays);
}

}  // namespace tviv::cli
