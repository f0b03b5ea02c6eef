#include "gl/shader_programs.hpp"

#include <GL/glext.h>

#include <stdexcept>
#include <string>

#include "tviv_render_shaders.hpp"

namespace tviv::render::gl {

namespace {

GLuint compile(GLenum type, const std::string& source) {
  GLuint s = glCreateShader(type);
  const char* src = source.c_str();
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader compile failed: ") + log);
  }
  return s;
}

GLuint link(const std::string& vs, const std::string& gs, const std::string& fs) {
  GLuint p = glCreateProgram();
  GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  GLuint g = gs.empty() ? 0 : compile(GL_GEOMETRY_SHADER, gs);
  glAttachShader(p, v);
  if (g) glAttachShader(p, g);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  if (g) glDeleteShader(g);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader link failed: ") + log);
  }
  return p;
}

std::string define(const char* name, bool on) {
  return std::string("#define ") + name + (on ? " 1\n" : " 0\n");
}

// The GLSL version line of kRequiredGlVersion, then the key as preprocessor switches (each 0 or
// 1, named after what it selects), then the colour map and the stage's body.
std::string with_header(const ProgramKey& key, const char* body) {
  const bool cpu = key.path == PtPath::cpu_triangles;
  const bool cover =
      key.path == PtPath::gs_covering_triangle || key.path == PtPath::cpu_covering_triangle;
  const bool ray = key.variant == PtVariant::ray;
  std::string s = "#version " +
                  std::to_string(kRequiredGlVersion.major * 100 + kRequiredGlVersion.minor * 10) +
                  " core\n";
  s += define("GS", key.path == PtPath::gs_triangles || key.path == PtPath::gs_covering_triangle);
  s += define("INTERPOLATED_EXACT", key.variant == PtVariant::exact && !cover);
  s += define("CHEAP", key.variant == PtVariant::cheap);
  s += define("RAY_STORAGE", ray && cpu);  // per fragment, from the CPU's storage buffer
  s += define("COVER", cover);
  s += define("COVER_ORTHO", key.path == PtPath::gs_covering_triangle &&
                                 key.camera == Projection::orthographic);
  s += define("COVER_FACES", key.path == PtPath::cpu_covering_triangle);
  s += define("COVER_PERSP", key.path == PtPath::gs_covering_triangle &&
                                 key.camera == Projection::perspective);
  s += "#define MOMENTS " + std::to_string(key.moment_pieces) + "\n";
  s += "#define MAX_KNOTS " + std::to_string(kMaxShaderKnots) + "\n";
  return s + shaders::colour_map + body;
}

}  // namespace

ProgramKey program_key(PtVariant variant, PtClassification where, Projection camera,
                       int moment_pieces) {
  ProgramKey key;
  key.variant = variant == PtVariant::exact && camera == Projection::perspective ? PtVariant::ray
                                                                                : variant;
  const bool cpu_cover = where == PtClassification::cpu_covering &&
                         key.variant == PtVariant::ray && camera == Projection::orthographic;
  key.path = where == PtClassification::cpu   ? PtPath::cpu_triangles
             : cpu_cover                     ? PtPath::cpu_covering_triangle
             : key.variant == PtVariant::ray ? PtPath::gs_covering_triangle
                                             : PtPath::gs_triangles;
  if (key.path == PtPath::gs_covering_triangle || cpu_cover) {
    key.camera = camera;
    key.moment_pieces = moment_pieces;
  }
  return key;
}

void ShaderPrograms::build() {
  for (int m = 0; m < 3; ++m)
    for (Projection camera : {Projection::orthographic, Projection::perspective}) {
      const ProgramKey key{PtVariant::ray, PtPath::gs_covering_triangle, camera, m};
      pt_[key] = link(with_header(key, shaders::pt_points_vert),
                      with_header(key, shaders::pt_classify_geom), with_header(key, shaders::pt_frag));
      if (camera != Projection::orthographic) continue;
      const ProgramKey cpu_key{PtVariant::ray, PtPath::cpu_covering_triangle, camera, m};
      pt_[cpu_key] = link(with_header(cpu_key, shaders::pt_covering_vert), "",
                          with_header(cpu_key, shaders::pt_frag));
    }
  for (PtVariant v : {PtVariant::exact, PtVariant::cheap, PtVariant::plain, PtVariant::ray}) {
    const ProgramKey cpu{v, PtPath::cpu_triangles, Projection::orthographic, 0};
    pt_[cpu] = link(with_header(cpu, shaders::pt_triangles_vert), "", with_header(cpu, shaders::pt_frag));
    // The ray variant with the geometry shader always takes the covering triangle.
    if (v == PtVariant::ray) continue;
    const ProgramKey gs{v, PtPath::gs_triangles, Projection::orthographic, 0};
    pt_[gs] = link(with_header(gs, shaders::pt_points_vert), with_header(gs, shaders::pt_classify_geom),
                   with_header(gs, shaders::pt_frag));
  }
  const ProgramKey plain_key{};
  surface_ = link(with_header(plain_key, shaders::surface_vert), "",
                  with_header(plain_key, shaders::surface_frag));
}

void ShaderPrograms::release() {
  for (const auto& [key, program] : pt_) glDeleteProgram(program);
  pt_.clear();
  glDeleteProgram(surface_);
  surface_ = 0;
}

GLuint ShaderPrograms::pt(const ProgramKey& key) const {
  const auto it = pt_.find(key);
  if (it == pt_.end()) throw std::logic_error("GlRenderer: no shader program for this draw list");
  return it->second;
}

}  // namespace tviv::render::gl
