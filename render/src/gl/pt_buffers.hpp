#pragma once
// The renderer's persistent buffers and vertex arrays: per frame, the tetrahedra are written into
// persistently mapped buffers that grow when a frame needs more (never reallocated otherwise),
// and the surfaces into a streamed vertex buffer.
#include <GL/gl.h>
#include <GL/glext.h>

#include <cstddef>

namespace tviv::render::gl {

// A point for the geometry-shader path (classification on the GPU side).
struct GsPoint {
  float x, y, z, t, dt;
};
static_assert(sizeof(GsPoint) == 20);

// A buffer allocated once with immutable storage and mapped persistently (write-only, coherent):
// no glBufferData / glMapBufferRange per frame, which on llvmpipe waited for the rasteriser.
// Grows (reallocates) only when a frame needs more than its capacity.
struct PersistentBuffer {
  GLuint id = 0;
  std::size_t capacity = 0;
  void* data = nullptr;

  // Returns true when the buffer object changed (bindings must be renewed).
  bool reserve(std::size_t bytes);
  void release();
  template <class T> T* as() const { return static_cast<T*>(data); }
};

// Everything the frame's geometry goes through. Needs the context current.
struct PtBuffers {
  // CPU classification: PT triangle vertices (PtVertex), their indices, and the ray variant's
  // per-tetrahedron rows (RayTet, a shader storage buffer).
  GLuint vao = 0;
  PersistentBuffer vbo, ebo, ssbo;
  // Geometry-shader classification: points (GsPoint) and four indices per tetrahedron.
  GLuint gs_vao = 0;
  PersistentBuffer gs_vbo, gs_ebo;
  // CPU covering triangles: corners (CoverVertex), non-indexed.
  GLuint cover_vao = 0;
  PersistentBuffer cover_vbo;
  // Boundary surfaces: position and weight per vertex, streamed per item.
  GLuint surface_vao = 0, surface_vbo = 0;

  void create();  // the vertex arrays and their attribute formats
  void release();
  void reserve_cpu(std::size_t tets, bool ray);
  void reserve_gs(std::size_t points, std::size_t tets);
  void reserve_cover(std::size_t vertices);
};

}  // namespace tviv::render::gl
