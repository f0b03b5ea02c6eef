#include "gl/context.hpp"

#include <cstdio>
#include <stdexcept>
#include <string>

namespace tviv::render::gl {

namespace {

std::string version_text(GlVersion v) {
  return std::to_string(v.major) + "." + std::to_string(v.minor);
}

}  // namespace

OsMesaContext::OsMesaContext() {
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, kRequiredGlVersion.major,
                         OSMESA_CONTEXT_MINOR_VERSION, kRequiredGlVersion.minor, 0};
  const std::string needed = "OpenGL " + version_text(kRequiredGlVersion) +
                             " core (shader storage buffers and persistently mapped buffers)";
  context_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!context_) throw std::runtime_error("OSMesa: cannot create an " + needed + " context");
  make_current();
  auto str = [](GLenum e) {
    const auto* s = glGetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  info_ = {str(GL_VERSION), str(GL_RENDERER), str(GL_SHADING_LANGUAGE_VERSION)};
  // OSMesa gives at least the version asked for or no context; check what the driver says.
  GlVersion got{0, 0};
  if (std::sscanf(info_.version.c_str(), "%d.%d", &got.major, &got.minor) != 2 ||
      got.major * 10 + got.minor < kRequiredGlVersion.major * 10 + kRequiredGlVersion.minor) {
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(context_);
    context_ = nullptr;
    throw std::runtime_error("OSMesa: the renderer needs " + needed + ", the driver gives " +
                             info_.version);
  }
}

OsMesaContext::~OsMesaContext() {
  if (!context_) return;
  // Unbind before destroying: a destroyed context left current made the next renderer's
  // OSMesaMakeCurrent crash (two renderers destroyed at exit).
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(context_);
}

void OsMesaContext::make_current() {
  if (!OSMesaMakeCurrent(context_, dummy_, GL_UNSIGNED_BYTE, 4, 4))
    throw std::runtime_error("OSMesaMakeCurrent failed");
}

void Framebuffers::release() {
  glDeleteFramebuffers(2, fbo_);
  glDeleteRenderbuffers(2, colour_rb_);
  fbo_[0] = fbo_[1] = colour_rb_[0] = colour_rb_[1] = 0;
}

void Framebuffers::make(int width, int height) {
  release();
  glGenFramebuffers(2, fbo_);
  glGenRenderbuffers(2, colour_rb_);
  const GLenum formats[2] = {GL_RGBA32F, GL_RG32F};
  for (int i = 0; i < 2; ++i) {
    glBindRenderbuffer(GL_RENDERBUFFER, colour_rb_[i]);
    glRenderbufferStorage(GL_RENDERBUFFER, formats[i], width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_[i]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb_[i]);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error(i == 0 ? "RGBA32F framebuffer incomplete" : "RG32F framebuffer incomplete");
  }
}

}  // namespace tviv::render::gl
