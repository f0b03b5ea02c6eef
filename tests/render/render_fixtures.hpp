#pragma once
// Scenes shared by the render tests: synthetic thick-tetrahedron meshes whose exact images are
// known (the constant plate) or computed independently (the CPU reference integrator).
#include <cmath>

#include "tviv/render/camera.hpp"
#include "tviv/render/draw_list.hpp"
#include "tviv/render/synthetic.hpp"

namespace tviv::render::test {

// The paper's constant plate: an 8 x 8 x 2 block of unit cubes inside the interval for all of
// t in [0, 1], as 4-simplices in general position projected along t. Summed dt = 1 everywhere.
inline ThickTetMesh constant_plate() {
  return synthetic::project_along_t(synthetic::swept_cubes(8, 8, 2, {0, 0, 0}, 0.0, 1.0));
}

// A block that moves by (3, 1, 0) from t = 0 to t = 1: a swept volume with varying dt and t.
inline ThickTetMesh moving_block() {
  return synthetic::project_along_t(
      synthetic::swept_cubes(4, 3, 3, {3, 1, 0}, 0.0, 1.0, {0, 0, 0}, [](int i, int j, int k) {
        return !(i == 1 && j == 1) || k == 0;  // a notch so that the silhouette is not convex
      }));
}

inline DrawList volume_list(const ThickTetMesh& mesh, double tau, PtVariant variant,
                            Compositing mode = Compositing::additive) {
  DrawList list;
  list.volumes.push_back({&mesh, tau, ColorMap::paper({0.0, 1.0})});
  list.variant = variant;
  list.compositing = mode;
  return list;
}

inline Camera camera_for(const DrawList& list, Projection projection, int size,
                         glm::dvec3 direction = {0.31, 0.23, -1.0}) {
  std::array<double, 3> lo, hi;
  bounds(list, lo, hi);
  return fit_camera(lo, hi, direction, projection, size, size);
}

}  // namespace tviv::render::test
