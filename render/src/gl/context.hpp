#pragma once
// The renderer's OSMesa context (core profile, the version of kRequiredGlVersion in
// gl_renderer.hpp) and its float framebuffers.
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include "tviv/render/gl_renderer.hpp"

namespace tviv::render::gl {

class OsMesaContext {
 public:
  // Creates the context and makes it current; throws std::runtime_error naming the version
  // needed when the driver cannot give it.
  OsMesaContext();
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  void make_current();
  const GlInfo& info() const { return info_; }

 private:
  OSMesaContext context_ = nullptr;
  // OSMesa needs a colour buffer to make a context current; everything is drawn into the
  // framebuffer objects below, so a 4 x 4 one does.
  unsigned char dummy_[4 * 4 * 4] = {};
  GlInfo info_;
};

// Accumulation targets of one size: RGBA32F (colour in the shader, or two pieces of moments) and
// RG32F (one piece of moments). Needs the context current.
class Framebuffers {
 public:
  enum Format { rgba32f = 0, rg32f = 1 };
  void make(int width, int height);
  void release();
  GLuint fbo(Format f) const { return fbo_[f]; }

 private:
  GLuint fbo_[2] = {0, 0}, colour_rb_[2] = {0, 0};
};

}  // namespace tviv::render::gl
