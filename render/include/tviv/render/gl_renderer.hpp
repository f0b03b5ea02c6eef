#pragma once
// The projected-tetrahedra renderer on OSMesa (Mesa llvmpipe), OpenGL core profile of the version
// kRequiredGlVersion below.
//
// Per tetrahedron, the Shirley-Tuchman classification runs either in a geometry shader (the
// default: one lines_adjacency primitive per tetrahedron, float) or on the CPU (oneTBB, double,
// into persistently mapped buffers): one vertex inside the triangle of the other three gives 3
// triangles around it; otherwise two edges cross and give 4 triangles around the crossing point.
// The thick vertex carries dz (the world length of its ray inside the tetrahedron) and t, dt at
// the front and back points; silhouette vertices have dz = 0. The fragment shader then computes
// the optical depth tau dz (dt_front + dt_back) / 2 (variant exact), or uses the product made at
// the vertices (cheap), or tau dz (plain). Under a perspective camera the exact variant
// intersects the fragment's ray with the tetrahedron's four face planes (barycentric rows from
// the geometry shader, or from a shader storage buffer on the CPU path). Accumulation is in an
// RGBA32F framebuffer with additive (or max) blending.
//
// The ray variant on the geometry-shader path (the fastest exact path) draws one triangle per
// tetrahedron covering its silhouette (pixels outside it get an empty segment) and interpolates
// what is affine in the pixel: orthographic, the ray parameters at the four face planes (entry =
// max over the faces the ray enters by, exit = min over the others) with t and dt at parameter
// 0; perspective, the barycentric rates along the ray, with the eye's barycentrics flat. When the
// colour map is the same for every volume, additive frames accumulate the moments (D, integral of
// t dt) of each piece of the map that a tetrahedron lies within in an RG32F (one piece) or RGBA32F
// (two) target, in passes of two pieces for lists over more, and the colour is formed after
// readback (render/src/gl/moments.hpp). PtClassification::cpu_covering computes the same covering
// triangles on the CPU (oneTBB, double) for the orthographic ray variant, with the ray parameters
// at the four face planes as the only interpolants, and draws them with a pass-through vertex
// shader (selectable; not faster per frame at 1024^2, bench/RESULTS.md session 8). Positions reach OpenGL in float relative to the camera's target
// (subtracted in double, the camera likewise), so a grid far from the origin renders as it does
// at the origin. bench/RESULTS.md (Rendering) has the measurements
// behind these choices and where a frame's time goes (llvmpipe's rasteriser threads).
#include <memory>
#include <string>

#include "tviv/render/camera.hpp"
#include "tviv/render/draw_list.hpp"
#include "tviv/render/image.hpp"

namespace tviv::render {

// The OpenGL version the renderer needs, core profile: 4.4, for shader storage buffers (4.3: the ray
// variant with CPU classification) and persistently mapped buffer storage (4.4: every frame's
// geometry). The shaders are GLSL of the same version; the constructor checks it.
struct GlVersion {
  int major, minor;
};
inline constexpr GlVersion kRequiredGlVersion{4, 4};

struct GlInfo {
  std::string version, renderer, glsl;
};

struct PtStats {
  // triangles: counted by the CPU classification only (0 with the geometry shader, whose count
  // would need a stalling query).
  std::size_t tets = 0, triangles = 0, surface_triangles = 0;
  // classify_s: CPU classification, or filling the point / index buffers for the geometry
  // shader; upload_draw_s: draw calls and the final glFinish (vertex work, setup, rasterisation).
  double classify_s = 0, upload_draw_s = 0, readback_s = 0;
  // Pieces of the colour map accumulated as moments (0: colour formed in the shader), counting
  // the clamped ends as constant pieces; see render/src/gl/moments.hpp.
  int moment_pieces = 0;
  // Accumulation passes (each a clear, draws and a readback): 1, or with moments over more than
  // two pieces one per two pieces, plus one for tetrahedra that span a knot of the map.
  int passes = 0;
  // Tetrahedra of a moments frame drawn with the colour in the shader (their t range spans a knot,
  // so the map is not linear over them).
  std::size_t shader_colour_tets = 0;
};

class GlRenderer {
 public:
  // Creates an OSMesa core-profile context and an RGBA32F framebuffer of the given size.
  // Throws std::runtime_error if OpenGL kRequiredGlVersion core is not available.
  GlRenderer(int width, int height);
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  const GlInfo& info() const;
  int width() const;
  int height() const;
  void resize(int width, int height);

  // Renders the list into a depth image (D_r, D_g, D_b, D), row 0 at the top. camera.width and
  // camera.height must equal the renderer's size.
  ImageF render(const DrawList& list, const Camera& camera, PtStats* stats = nullptr);
  // The same into `image`, whose storage is reused when it already has the renderer's size (a
  // fresh 1024^2 float image costs about 45 ms of page faults in this VM, a tenth of a frame).
  void render(const DrawList& list, const Camera& camera, ImageF& image, PtStats* stats = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tviv::render
