#pragma once
// The "auto" extinction rule: tau chosen from the data, so that an image is readable whatever the
// volume's size and time span. A cheap estimate (the CPU reference integrator at about 96 x 96
// pixels with tau = 1, i.e. the per-pixel integral of dt along the ray) gives the distribution of
// depths over the covered pixels; tau makes the chosen percentile of them reach the target
// opacity: 1 - exp(-tau q) = target. Deterministic (the reference is).
#include "tviv/core/meshes.hpp"
#include "tviv/render/camera.hpp"

namespace tviv::render {

struct AutoTauOptions {
  double percentile = 0.5;       // of the covered pixels' depths (0 = smallest, 1 = largest)
  double target_opacity = 0.85;  // opacity 1 - e^-D of that pixel
  int estimate_pixels = 96;      // size of the estimate image along its longer side
  bool ignore_dt = false;        // volumetric boundaries: depth is tau x length (dt = 1)
};

// Returns 0 when no pixel is covered (the caller then needs another rule).
double auto_tau(const ThickTetMesh& mesh, const Camera& camera, const AutoTauOptions& options = {});

}  // namespace tviv::render
