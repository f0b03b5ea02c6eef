#pragma once
// What a renderer draws: thick tetrahedra with a transfer function, and boundary surfaces. Both
// the OpenGL projected-tetrahedra renderer and the CPU reference integrator take a DrawList and a
// Camera and return a depth image (see image.hpp), so that they can be compared pixel by pixel.
#include <array>
#include <string>
#include <vector>

#include "tviv/core/meshes.hpp"

namespace tviv::render {

// Piecewise-linear colour of t, clamped outside [times.front(), times.back()].
struct ColorMap {
  std::vector<double> times;
  std::vector<std::array<float, 3>> colours;
  std::array<double, 3> at(double t) const;

  static ColorMap constant(std::array<float, 3> colour);
  // The paper's schemes: 2 steps green -> red, 3 steps blue -> green -> red (times given); with 3
  // or more steps the end colours are doubled (see draw_list.cpp) so that persisting regions are white.
  static ColorMap paper(const std::vector<double>& step_times);
};

// How the optical depth of one tetrahedron is computed per fragment.
enum class PtVariant {
  exact,  // orthographic: dz and mean dt interpolated separately, multiplied per fragment;
          // perspective: the fragment's ray intersected with the tetrahedron's faces
  cheap,  // dz x mean dt multiplied at the triangle vertices, the product interpolated
  plain,  // plain PT, no dt: tau x dz (the paper's Table 1 / Figure 4 baseline)
  ray,    // exact by ray / face intersection per fragment over the silhouette, for any camera
          // (with the geometry shader: one covering triangle per tetrahedron, what is affine in
          // the pixel interpolated; the fastest exact path)
};

// Where the Shirley-Tuchman classification of each tetrahedron runs (see bench/RESULTS.md for
// which is faster on this machine; both pass the same accuracy tests).
enum class PtClassification {
  cpu,              // oneTBB on the CPU, into persistently mapped vertex / index buffers
  geometry_shader,  // one lines_adjacency primitive per tetrahedron, 1 to 4 triangles emitted
  cpu_covering,     // the ray variant, orthographic: oneTBB computes each tetrahedron's triangles
                    // over its silhouette with the values the fragment shader intersects (in
                    // double), a pass-through vertex shader draws them; every other variant and
                    // camera as geometry_shader
};

enum class Compositing {
  additive,  // optical depths summed, order-independent
  maximum,   // per-pixel maximum of each tetrahedron's contribution
};

struct VolumeItem {
  const ThickTetMesh* mesh = nullptr;
  double tau = 1.0;  // extinction per unit length per unit dt
  ColorMap colours;
};

struct SurfaceItem {
  const TriMesh3* mesh = nullptr;
  std::array<float, 3> colour{1, 1, 1};
  // Each crossing adds optical depth opacity_depth x shade, shade = 0.3 + 0.7 |n . forward|.
  double opacity_depth = 0.5;
};

struct DrawList {
  std::vector<VolumeItem> volumes;
  std::vector<SurfaceItem> surfaces;
  PtVariant variant = PtVariant::exact;
  Compositing compositing = Compositing::additive;
  // The geometry shader is the default: same fragment cost, and the non-fragment part of a frame
  // (1 x 1 viewport) about 1.6x faster than CPU classification (bench/RESULTS.md, Rendering).
  PtClassification classification = PtClassification::geometry_shader;
  // With additive compositing, the ray variant on the geometry shader and one colour map for
  // every volume, the renderer accumulates the map's moments per linear piece and forms the
  // colour after readback (exact for every tetrahedron within one piece of the map; see
  // render/src/gl/moments.hpp). false forms the colour in the shader instead (for comparisons).
  bool colour_moments = true;
};

const char* to_string(PtVariant v);
const char* to_string(Compositing c);
const char* to_string(PtClassification c);

// A TetMesh3 (a volumetric boundary) as thick tetrahedra with dt = 1 everywhere: with the plain
// optical model that is exactly "PT without dt".
ThickTetMesh unit_thickness(const TetMesh3& mesh);

// Bounding box of everything in the list.
void bounds(const DrawList& list, std::array<double, 3>& lo, std::array<double, 3>& hi);

}  // namespace tviv::render
