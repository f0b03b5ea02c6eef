#include "gl/pt_buffers.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "gl/cpu_classification.hpp"

namespace tviv::render::gl {

bool PersistentBuffer::reserve(std::size_t bytes) {
  if (bytes <= capacity && id) return false;
  release();
  capacity = std::max<std::size_t>(bytes + bytes / 2, 1 << 16);
  const GLbitfield flags = GL_MAP_WRITE_BIT | GL_MAP_PERSISTENT_BIT | GL_MAP_COHERENT_BIT;
  // (libOSMesa exports no direct-state-access entry points: bind to a scratch target.)
  glGenBuffers(1, &id);
  glBindBuffer(GL_COPY_WRITE_BUFFER, id);
  glBufferStorage(GL_COPY_WRITE_BUFFER, GLsizeiptr(capacity), nullptr, flags);
  data = glMapBufferRange(GL_COPY_WRITE_BUFFER, 0, GLsizeiptr(capacity), flags);
  if (!data) throw std::runtime_error("glMapNamedBufferRange (persistent) failed");
  return true;
}

void PersistentBuffer::release() {
  if (!id) return;
  glBindBuffer(GL_COPY_WRITE_BUFFER, id);
  glUnmapBuffer(GL_COPY_WRITE_BUFFER);
  glDeleteBuffers(1, &id);
  id = 0;
  capacity = 0;
  data = nullptr;
}

void PtBuffers::create() {
  // CPU path: PT triangles with their attributes (binding 0).
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  auto attrib = [&](GLuint a, int n, GLenum type, std::size_t offset) {  // on the bound VAO
    if (type == GL_FLOAT) glVertexAttribFormat(a, n, GL_FLOAT, GL_FALSE, GLuint(offset));
    else glVertexAttribIFormat(a, n, type, GLuint(offset));
    glVertexAttribBinding(a, 0);
    glEnableVertexAttribArray(a);
  };
  attrib(0, 3, GL_FLOAT, offsetof(PtVertex, x));
  attrib(1, 1, GL_FLOAT, offsetof(PtVertex, dz));
  attrib(2, 2, GL_FLOAT, offsetof(PtVertex, t_front));
  attrib(3, 2, GL_FLOAT, offsetof(PtVertex, dt_front));
  attrib(4, 1, GL_UNSIGNED_INT, offsetof(PtVertex, tet));
  attrib(5, 2, GL_FLOAT, offsetof(PtVertex, dt_min));
  // Geometry-shader path: points with t and dt, four indices per tetrahedron.
  glGenVertexArrays(1, &gs_vao);
  glBindVertexArray(gs_vao);
  attrib(0, 3, GL_FLOAT, offsetof(GsPoint, x));
  attrib(1, 1, GL_FLOAT, offsetof(GsPoint, t));
  attrib(2, 1, GL_FLOAT, offsetof(GsPoint, dt));
  // CPU covering triangles: corners with the ray variant's values.
  glGenVertexArrays(1, &cover_vao);
  glBindVertexArray(cover_vao);
  attrib(0, 3, GL_FLOAT, offsetof(CoverVertex, ndc));
  attrib(1, 4, GL_FLOAT, offsetof(CoverVertex, face));
  attrib(2, 4, GL_FLOAT, offsetof(CoverVertex, rate));
  attrib(3, 4, GL_FLOAT, offsetof(CoverVertex, t));
  attrib(4, 4, GL_FLOAT, offsetof(CoverVertex, dt));

  glGenVertexArrays(1, &surface_vao);
  glBindVertexArray(surface_vao);
  glGenBuffers(1, &surface_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, surface_vbo);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 16, (void*)0);
  glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, 16, (void*)12);
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glBindVertexArray(0);
}

void PtBuffers::release() {
  for (PersistentBuffer* b : {&vbo, &ebo, &ssbo, &gs_vbo, &gs_ebo, &cover_vbo}) b->release();
  glDeleteBuffers(1, &surface_vbo);
  GLuint vaos[] = {vao, gs_vao, cover_vao, surface_vao};
  glDeleteVertexArrays(4, vaos);
  vao = gs_vao = cover_vao = surface_vao = surface_vbo = 0;
}

void PtBuffers::reserve_cpu(std::size_t tets, bool ray) {
  glBindVertexArray(vao);
  if (vbo.reserve(tets * kVerticesPerTet * sizeof(PtVertex)))
    glBindVertexBuffer(0, vbo.id, 0, sizeof(PtVertex));
  if (ebo.reserve(tets * kIndicesPerTet * sizeof(std::uint32_t)))
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo.id);
  if (ray) ssbo.reserve(tets * sizeof(RayTet));
}

void PtBuffers::reserve_gs(std::size_t points, std::size_t tets) {
  glBindVertexArray(gs_vao);
  if (gs_vbo.reserve(points * sizeof(GsPoint)))
    glBindVertexBuffer(0, gs_vbo.id, 0, sizeof(GsPoint));
  if (gs_ebo.reserve(tets * 4 * sizeof(std::uint32_t)))
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gs_ebo.id);
}

void PtBuffers::reserve_cover(std::size_t vertices) {
  glBindVertexArray(cover_vao);
  if (cover_vbo.reserve(vertices * sizeof(CoverVertex)))
    glBindVertexBuffer(0, cover_vbo.id, 0, sizeof(CoverVertex));
}

}  // namespace tviv::render::gl
