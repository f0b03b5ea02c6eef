#include "scene_tau.hpp"

#include <algorithm>

namespace tviv::cli {

using namespace tviv::render;

VolumeTau::VolumeTau(const Scene& scene, const Camera& camera, double diagonal, double span)
    : boundary_surfaces_(!scene.boundary_surfaces.empty()) {
  fallback_ = 50.0 / (diagonal * (span > 0 ? span : 1.0));
  if (scene.tau > 0) {
    draw_tau_ = tau_ = scene.tau;
    return;
  }
  AutoTauOptions& o = options_;
  // Maximum intensity too reads its tau off its own frame: the splat estimates the SUM of the
  // depths along a ray, 9 times the largest single tetrahedron's at the median pixel of the
  // viscous-fingers scene (bench/RESULTS.md, Session 7: pictures), which left the maximum nearly
  // black. The maximum is linear in tau as the sum is (max(tau x) = tau max(x)), so the image
  // rule holds for it.
  o.rule = scene.tau_reference ? AutoTauRule::reference : AutoTauRule::image;
  o.target_opacity = boundary_surfaces_ ? 0.5 : 0.85;
  if (!scene.volume) return;
  if (o.rule == AutoTauRule::image) from_image_ = true;
  else estimate_.emplace(camera, o);
}

void VolumeTau::add(const ThickTetMesh& piece) {
  if (estimate_) estimate_->add(piece);
}

double VolumeTau::finish(const ImageF* drawn) {
  if (estimate_) tau_ = estimate_->finish();
  if (from_image_ && drawn) tau_ = tau_from_depth_image(*drawn, options_) * draw_tau_;
  if (!(tau_ > 0)) tau_ = fallback_;
  return tau_;
}

std::string VolumeTau::detail() const {
  const std::string opacity = boundary_surfaces_ ? "0.5" : "0.85";
  if (from_image_) return "median covered pixel of the frame drawn at tau 1, at opacity " + opacity;
  return "median covered pixel of a reference estimate at opacity " + opacity +
         ", accumulated over the step pairs";
}

LayerTau::LayerTau(const Scene& scene, const Camera& camera, double diagonal, std::size_t layer_count)
    : fallback_(4.0 / diagonal) {
  if (scene.tau > 0) return;
  AutoTauOptions o;
  o.rule = scene.tau_reference ? AutoTauRule::reference : AutoTauRule::splat;
  o.ignore_dt = true;
  for (std::size_t i = 0; i < layer_count; ++i) estimates_.emplace_back(camera, o);
}

void LayerTau::add(std::size_t layer, const ThickTetMesh& piece) {
  if (layer < estimates_.size()) estimates_[layer].add(piece);
}

double LayerTau::finish() {
  tau_ = 0;
  for (const AutoTauEstimate& e : estimates_) {
    const double t = e.finish();
    if (t > 0) tau_ = tau_ > 0 ? std::min(tau_, t) : t;
  }
  if (!(tau_ > 0)) tau_ = fallback_;
  return tau_;
}

}  // namespace tviv::cli
