#pragma once
// The renderer's shader programs (sources in render/shaders/*.glsl, embedded at build time),
// linked once per context and looked up by what they draw.
#include <GL/gl.h>

#include <compare>
#include <map>

#include "tviv/render/camera.hpp"
#include "tviv/render/draw_list.hpp"
#include "tviv/render/gl_renderer.hpp"

namespace tviv::render::gl {

// Knots of a colour map formed in the shader (the uniform arrays of colour_map.glsl); a map with
// more is cut to its first kMaxShaderKnots there. The moments path has no such limit.
constexpr int kMaxShaderKnots = 64;

// How a tetrahedron reaches the fragment shader.
enum class PtPath {
  cpu_triangles,          // classified on the CPU, its 3 or 4 triangles drawn
  gs_triangles,           // classified in the geometry shader, which emits the triangles
  gs_covering_triangle,   // one triangle over the silhouette from the geometry shader; the ray's
                          // segment from what is affine in the pixel (variant ray only)
  cpu_covering_triangle,  // the same interpolants computed on the CPU for the silhouette's
                          // triangles, drawn by a pass-through vertex shader (ray, orthographic)
};

struct ProgramKey {
  // exact (dz and dt interpolated), cheap, plain, or ray (intersection per fragment: from the
  // storage buffer on cpu_triangles, interpolated plane parameters on gs_covering_triangle).
  PtVariant variant = PtVariant::exact;
  PtPath path = PtPath::cpu_triangles;
  // Only gs_covering_triangle depends on the camera (orthographic: ray parameters at the face
  // planes; perspective: barycentric rates along the ray); elsewhere it is orthographic
  // (cpu_covering_triangle is orthographic only).
  Projection camera = Projection::orthographic;
  // Linear pieces of the colour map accumulated as moment pairs (0: colour in the shader; 1 or
  // 2 on the covering-triangle paths only).
  int moment_pieces = 0;
  auto operator<=>(const ProgramKey&) const = default;
};

// The key of the program that draws `variant` classified `where` under `camera`: exact under
// perspective is the ray variant, and the ray variant with the geometry shader takes the
// covering triangle (the only path that keeps the camera and the moment pieces). cpu_covering
// draws the orthographic ray variant from the CPU's covering triangles and everything else as
// geometry_shader does.
ProgramKey program_key(PtVariant variant, PtClassification where, Projection camera,
                       int moment_pieces);

class ShaderPrograms {
 public:
  // Compiles and links every program (the context must be current); throws std::runtime_error
  // with the driver's log on failure.
  void build();
  void release();
  GLuint pt(const ProgramKey& key) const;  // throws std::logic_error for a key never built
  GLuint surface() const { return surface_; }

 private:
  std::map<ProgramKey, GLuint> pt_;
  GLuint surface_ = 0;
};

}  // namespace tviv::render::gl
