#pragma once
// The CPU reference integrator: every pixel's ray (double precision) intersected exactly with
// every tetrahedron and triangle it meets, the optical model integrated in closed form:
//   per tetrahedron, D = tau L (dt_in + dt_out) / 2 (dt is linear along the ray), and the colour
//   weighted depth tau integral c(t(s)) dt(s) ds by Simpson's rule on each piece of the segment
//   where c is linear (t and dt are linear, so the integrand is quadratic and Simpson is exact).
// Whether a ray meets a tetrahedron or triangle is decided by exact predicates with a tie rule
// (simulation of simplicity on the pixel's line, see reference.cpp): a ray that lies in a face
// shared by two tetrahedra, or passes through a shared edge or vertex, is counted exactly once.
// Tetrahedra are binned into screen tiles; tiles run in parallel (oneTBB) and each pixel sums its
// tetrahedra in index order, so the image is identical at any thread count.
#include "tviv/render/camera.hpp"
#include "tviv/render/draw_list.hpp"
#include "tviv/render/image.hpp"

namespace tviv::render {

// Integrates the model named by list.variant: plain means tau L (no dt); exact, ray and cheap
// mean the true model with dt (cheap is an approximation of it, not a model of its own).
// list.compositing is honoured (maximum: per channel, the largest single contribution).
ImageF render_reference(const DrawList& list, const Camera& camera);

}  // namespace tviv::render
