#pragma once
// One back end's images of a scene (the projected-tetrahedra renderer, or the CPU reference),
// drawn piece by piece: the volume's step pairs accumulate into one depth image (sum or max, in
// pair order, render/accumulate.hpp), the boundary surfaces into their own (they have their own
// optical depth, not scaled by the volume's tau), the layers into theirs (scene_layers.hpp).
// finish() scales by the taus chosen over the pass, tone maps and composites.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "scene_layers.hpp"
#include "scene_stages.hpp"
#include "tviv/render/accumulate.hpp"
#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/scene.hpp"

namespace tviv::cli {

class SceneCanvas {
 public:
  // reference: draw with the CPU reference; otherwise opens the OpenGL context (stage
  // "gl_context", its strings in *gl).
  SceneCanvas(const render::Scene& scene, const render::Camera& camera, bool reference,
              std::size_t layer_images, StageLog& log, render::GlInfo* gl);

  // One piece of the volume, with its colours, drawn at `tau`.
  void draw_volume(const ThickTetMesh& piece, const render::ColorMap& colours, double tau);
  // One piece of a layer into layer image `image`.
  void draw_layer(std::size_t image, const render::DrawList& list);
  // The boundary surfaces (drawn once: they lie at the first and last steps).
  void draw_surfaces(const std::vector<render::SurfaceItem>& surfaces);

  // Where each piece's depth image goes instead of being added here (a distributed run draws
  // on every rank and adds on rank 0: distributed_render.cpp): target -1 the volume, i >= 0
  // layer image i. add_piece adds a piece drawn elsewhere, as drawing it here would.
  using PieceRecorder = std::function<void(int target, const render::ImageF& depth)>;
  void record_pieces(PieceRecorder recorder) { recorder_ = std::move(recorder); }
  void add_piece(int target, const render::ImageF& depth);

  // The volume's depth image as drawn (the pieces accumulated, unscaled).
  render::ImageF volume_depth() const { return volume_.result(); }

  // The display image: the volume's depth times volume_scale (plus the surfaces), the layers'
  // times layer_scale, composited as scene_layers.hpp says.
  render::ImageF finish(const std::vector<Layer>& layers, double volume_scale, double layer_scale);

 private:
  const render::ImageF& draw(const render::DrawList& list);
  std::string stage(const std::string& name) const { return prefix_ + name; }

  const render::Scene& scene_;
  const render::Camera& camera_;
  bool reference_;
  std::string prefix_;
  StageLog& log_;
  std::unique_ptr<render::GlRenderer> gl_;
  render::ImageF scratch_;
  render::DepthAccumulator volume_;
  render::ImageF surfaces_;  // empty unless drawn
  std::vector<render::DepthAccumulator> layers_;
  PieceRecorder recorder_;
};

}  // namespace tviv::cli
