#pragma once
// The "auto" extinction rule: tau chosen from the data, so that an image is readable whatever the
// volume's size and time span. An estimate of the per-pixel integral of dt along the ray (tau = 1)
// at about 96 x 96 pixels gives the distribution of depths over the covered pixels; tau makes
// the chosen percentile of them reach the target opacity: 1 - exp(-tau q) = target.
//
// Three estimates (AutoTauRule):
//  - image (what scenes use with additive compositing): the frame itself. A depth image is linear
//    in tau, so a stream draws at tau = 1 and its accumulated image (channel D, the integral of
//    dt along each pixel's ray) IS the estimate, at full resolution and exact at pixel centres,
//    for the cost of one nth_element over the covered pixels: no pass over the tetrahedra at all
//    (tau_from_depth_image). A maximum-intensity frame holds maxima; the rule applies to them
//    as they are (scenes do so: the splat's sums are several times the maxima, 9 times on the
//    viscous-fingers scene, which left the maximum nearly black).
//  - splat: each tetrahedron's mass, integral of dt dV = volume x mean vertex dt,
//    is added to the estimate pixels it projects to (points inside it, one per pixel its screen
//    box spans), divided by the world area a pixel covers at that depth; a pixel's sum is then
//    the mean of its ray depths. One pass over points and tetrahedra, no ray casting: a few
//    percent of a render (bench_render, AutoTau rows), and per-pair masses add, so a stream can
//    sum them. Covered pixels on the silhouette get a partial mass (the reference samples pixel
//    centres), which lowers the median a little: within 10 % of the reference rule's tau on the
//    shared scenes (tests/render/auto_tau_test.cpp, bench/RESULTS.md).
//  - reference: the CPU reference integrator's image (exact per-pixel-centre depths). Its cost
//    grows with tetrahedra x covered pixels and exceeded the render itself at 20 steps.
// Both are deterministic (same value at any thread count).
//
// Both estimates are sums over tetrahedra (masses, or the reference's additive depths), so a
// stream accumulates them piece by piece (AutoTauEstimate::add per step pair, in pair order) and
// chooses tau once at the end (finish): one pass over the volume, which need not be held.
#include <vector>

#include "tviv/core/meshes.hpp"
#include "tviv/render/camera.hpp"
#include "tviv/render/image.hpp"

namespace tviv::render {

enum class AutoTauRule { image, splat, reference };

struct AutoTauOptions {
  AutoTauRule rule = AutoTauRule::splat;
  double percentile = 0.5;       // of the covered pixels' depths (0 = smallest, 1 = largest)
  double target_opacity = 0.85;  // opacity 1 - e^-D of that pixel
  int estimate_pixels = 96;      // size of the estimate image along its longer side
  bool ignore_dt = false;        // volumetric boundaries: depth is tau x length (dt = 1)
};

// The estimate accumulated over pieces of a volume (the step pairs of a stream).
class AutoTauEstimate {
 public:
  AutoTauEstimate(const Camera& camera, const AutoTauOptions& options = {});
  // Adds a piece's per-pixel depths (at tau = 1) to the estimate.
  void add(const ThickTetMesh& piece);
  // The tau that brings the chosen percentile of the covered pixels to the target opacity; 0
  // when no pixel is covered (the caller then needs another rule).
  double finish() const;

 private:
  AutoTauOptions options_;
  Camera small_;               // the estimate's camera (same view, about estimate_pixels wide)
  std::vector<double> depth_;  // per estimate pixel, the depth summed over the pieces
};

// The rule's percentile of the covered pixels' depths (> 0), brought to the target opacity; 0 when
// nothing is covered. Shared by the estimates and the image rule.
double tau_from_covered_depths(std::vector<double> covered, const AutoTauOptions& options);

// The image rule: `depth` is a frame drawn at tau = 1 (channel D); its covered pixels are the
// estimate.
double tau_from_depth_image(const ImageF& depth, const AutoTauOptions& options = {});

// The estimate of one whole mesh: AutoTauEstimate(camera, options), add(mesh), finish().
double auto_tau(const ThickTetMesh& mesh, const Camera& camera, const AutoTauOptions& options = {});

}  // namespace tviv::render
