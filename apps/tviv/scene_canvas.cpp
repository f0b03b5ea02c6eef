#include "scene_canvas.hpp"

#include "tviv/render/reference.hpp"

namespace tviv::cli {

using namespace tviv::render;

SceneCanvas::SceneCanvas(const Scene& scene, const Camera& camera, bool reference,
                         std::size_t layer_images, StageLog& log, GlInfo* gl)
    : scene_(scene), camera_(camera), reference_(reference), prefix_(reference ? "reference_" : ""),
      log_(log),
      volume_(camera.width, camera.height,
              scene.maximum_intensity ? Compositing::maximum : Compositing::additive) {
  for (std::size_t i = 0; i < layer_images; ++i) layers_.emplace_back(camera.width, camera.height);
  if (!reference) {
    auto t = log_.time("gl_context");
    gl_ = std::make_unique<GlRenderer>(camera.width, camera.height);
    if (gl) *gl = gl_->info();
    t.done(gl_->info().version + " / " + gl_->info().renderer);
  }
}

const ImageF& SceneCanvas::draw(const DrawList& list) {
  if (reference_) scratch_ = render_reference(list, camera_);
  else gl_->render(list, camera_, scratch_);
  return scratch_;
}

void SceneCanvas::draw_volume(const ThickTetMesh& piece, const ColorMap& colours, double tau) {
  if (piece.tets.empty()) return;  // nothing to add (and no frame to read back)
  auto t = log_.time(stage("render_volume"));
  DrawList list;
  list.variant = scene_.variant;
  list.classification = scene_.classification;
  list.compositing = volume_.compositing();
  list.volumes.push_back({&piece, tau, colours});
  if (recorder_) recorder_(-1, draw(list));
  else volume_.add(draw(list));
  t.done(std::string(to_string(list.compositing)) + ", " +
         (reference_ ? std::string("reference")
                     : std::string(to_string(list.variant)) + ", " + to_string(list.classification)));
}

void SceneCanvas::draw_layer(std::size_t image, const DrawList& list) {
  if (list.volumes.empty() || list.volumes.front().mesh->tets.empty()) return;
  auto t = log_.time(stage("render_boundaries"));
  if (recorder_) recorder_(static_cast<int>(image), draw(list));
  else layers_.at(image).add(draw(list));
  t.done();
}

void SceneCanvas::add_piece(int target, const ImageF& depth) {
  if (target < 0) volume_.add(depth);
  else layers_.at(static_cast<std::size_t>(target)).add(depth);
}

void SceneCanvas::draw_surfaces(const std::vector<SurfaceItem>& surfaces) {
  if (surfaces.empty()) return;
  // Drawn under the volume's stage name, as when volume and surfaces were one list.
  auto t = log_.time(stage(scene_.volume ? "render_volume" : "render_surfaces"));
  DrawList list;
  list.variant = scene_.variant;
  list.classification = scene_.classification;
  list.compositing = volume_.compositing();
  list.surfaces = surfaces;
  surfaces_ = draw(list);
  t.done(std::string(to_string(list.compositing)) + ", " +
         (reference_ ? std::string("reference")
                     : std::string(to_string(list.variant)) + ", " + to_string(list.classification)));
}

ImageF SceneCanvas::finish(const std::vector<Layer>& layers, double volume_scale, double layer_scale) {
  ImageF volume_display;
  if (scene_.volume || surfaces_.width > 0) {
    ImageF depth = volume_.result(volume_scale);
    if (surfaces_.width > 0) combine_depth(depth, surfaces_, volume_.compositing());
    volume_display = tone_map(depth);
  }
  if (layers.empty()) return volume_display;
  std::vector<ImageF> depths;
  for (const DepthAccumulator& a : layers_) depths.push_back(a.result(layer_scale));
  if (scene_.priority_sort) {
    log_.detail(stage("render_boundaries"), std::to_string(layers.size()) + " layers");
    auto s = log_.time(stage("priority_sort"));
    ImageF layered = composite_layers(scene_, layers, depths);
    s.done("over, front to back by priority");
    if (volume_display.width == 0) return layered;
    return composite_over({layered, volume_display});
  }
  log_.detail(stage("render_boundaries"), std::to_string(layers.size()) + " layers, additive");
  ImageF layered = composite_layers(scene_, layers, depths);
  if (volume_display.width == 0) return layered;
  return composite_over({layered, volume_display});
}

}  // namespace tviv::cli
