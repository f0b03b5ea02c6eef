#pragma once
// The extinction of a scene, chosen in the same pass that draws it. A depth image is linear in
// tau (render/accumulate.hpp), so with "auto" every piece is drawn at tau = 1 and the
// accumulated image is scaled by the chosen tau at the end; an explicit tau is drawn as it is
// (scale 1).
//  - The volume: the median covered pixel reaches opacity 0.85, or 0.5 when boundary surfaces
//    are drawn with it (so that they show through); the box rule 50 / (diagonal x span) when
//    nothing is covered. Which pixels (render/auto_tau.hpp): with additive compositing those of
//    the frame itself, drawn at tau = 1 (the image rule: no pass over the tetrahedra), with
//    maximum intensity as with additive compositing (its frame holds each pixel's largest
//    single-tetrahedron depth, which the rule brings to the target as it does a sum); with
//    "auto-reference" the CPU reference's estimate (of the sums, also for maximum intensity).
//  - The volumetric boundaries (dt = 1, a constant colour each): the same percentile rule per
//    layer at 0.85, the smallest over the layers so that none saturates; with an explicit scene
//    tau, or when nothing is covered, the box rule 4 / diagonal.
#include <optional>
#include <string>
#include <vector>

#include "tviv/core/meshes.hpp"
#include "tviv/render/auto_tau.hpp"
#include "tviv/render/scene.hpp"

namespace tviv::cli {

class VolumeTau {
 public:
  VolumeTau(const render::Scene& scene, const render::Camera& camera, double diagonal, double span);
  // The tau pieces are drawn with: the scene's, or 1 under "auto".
  double draw_tau() const { return draw_tau_; }
  bool estimating() const { return estimate_.has_value(); }
  // Whether finish() needs the volume's depth image as drawn (the image rule).
  bool from_image() const { return from_image_; }
  void add(const ThickTetMesh& piece);
  // The tau, and the factor the image drawn at draw_tau() is scaled by; `drawn` is the
  // volume's accumulated depth image at draw_tau() (used by the image rule only).
  double finish(const render::ImageF* drawn = nullptr);
  double scale() const { return tau_ / draw_tau_; }
  std::string detail() const;

 private:
  double draw_tau_ = 1, tau_ = 0, fallback_ = 0;
  bool boundary_surfaces_ = false, from_image_ = false;
  render::AutoTauOptions options_;
  std::optional<render::AutoTauEstimate> estimate_;
};

class LayerTau {
 public:
  // One estimate per layer (layer_count of them) unless the scene's tau is explicit.
  LayerTau(const render::Scene& scene, const render::Camera& camera, double diagonal,
           std::size_t layer_count);
  bool estimating() const { return !estimates_.empty(); }
  void add(std::size_t layer, const ThickTetMesh& piece);
  double finish();  // layers are drawn at tau 1: this is also their scale
  double tau() const { return tau_; }

 private:
  double tau_ = 0, fallback_ = 0;
  std::vector<render::AutoTauEstimate> estimates_;
};

}  // namespace tviv::cli
