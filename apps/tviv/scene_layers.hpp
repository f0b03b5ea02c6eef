#pragma once
// The volumetric boundaries of a scene as layers (paper 4.3.3): each a constant colour, drawn
// without dt (dt = 1), accumulated piece by piece into its own depth image when the layers are
// priority-sorted (the later step in front: end > start > iso beta > iso alpha), or all into one
// additive image otherwise; then tone mapped and composited over the volume.
#include <vector>

#include "tviv/core/meshes.hpp"
#include "tviv/render/draw_list.hpp"
#include "tviv/render/image.hpp"
#include "tviv/render/scene.hpp"

namespace tviv::cli {

struct Layer {
  render::VolumeBoundary which;
  int priority;  // higher is drawn in front
};

// The scene's volumetric boundaries as layers, in the scene's order.
std::vector<Layer> scene_layers(const render::Scene& scene);

// How many depth images the layers accumulate into: one per layer when priority-sorted, else one.
std::size_t layer_image_count(const render::Scene& scene, const std::vector<Layer>& layers);
// The image layer i accumulates into.
std::size_t layer_image(const render::Scene& scene, std::size_t layer);

// A layer has dt = 1, where plain PT (tau dz) is already exact; the ray variant computes the
// same length and is the faster path with the geometry shader (bench/RESULTS.md, Rendering).
render::PtVariant layer_variant(const render::Scene& scene);

// The draw list of one piece of layer `layer` (tau 1: layers are scaled at the end).
render::DrawList layer_list(const render::Scene& scene, const Layer& layer, const ThickTetMesh& piece);

// The layers' display image from their accumulated depth images (already scaled by their tau):
// each tone mapped with its colour and composited front to back by priority, or the one
// additive image tone mapped.
render::ImageF composite_layers(const render::Scene& scene, const std::vector<Layer>& layers,
                                const std::vector<render::ImageF>& depths);

}  // namespace tviv::cli
