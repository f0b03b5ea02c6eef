#pragma once
// Shirley-Tuchman classification of tetrahedra on the CPU (in double, one tetrahedron at a time,
// into the persistently mapped vertex / index buffers), and the per-tetrahedron rows of the ray
// variant's storage buffer.
#include <array>
#include <cstdint>

#include <glm/glm.hpp>

#include "tviv/core/meshes.hpp"

namespace tviv::render::gl {

// One vertex of a PT triangle: position, dz, t and dt at the front and back points, and the
// tetrahedron's index in its batch (for the ray-intersection variant).
struct PtVertex {
  float x, y, z;
  float dz;
  float t_front, t_back;
  float dt_front, dt_back;
  float dt_min, dt_max;  // range of dt over the tetrahedron (clamps extrapolation on slivers)
  std::uint32_t tet;
};
static_assert(sizeof(PtVertex) == 44);

// Per tetrahedron for the ray variant: the affine maps p -> barycentric coordinate i (rows), and
// t and dt at the four vertices.
struct RayTet {
  float row[4][4];
  float t[4];
  float dt[4];
};
static_assert(sizeof(RayTet) == 96);

constexpr int kVerticesPerTet = 5;
constexpr int kIndicesPerTet = 12;

// A mesh point relative to the frame's centre, in double: only such differences are converted to
// float. Mesh points are relative to the mesh's origin (meshes.hpp); `shift` = origin - centre is
// formed first (mesh_shift), so a mesh far from (0, 0, 0) keeps its points' precision. With origin
// 0 this is q - centre, bit for bit.
inline glm::dvec3 relative_to(const std::array<double, 3>& q, const glm::dvec3& shift) {
  return glm::dvec3(q[0] + shift.x, q[1] + shift.y, q[2] + shift.z);
}

template <class Mesh>
glm::dvec3 mesh_shift(const Mesh& mesh, const glm::dvec3& centre) {
  return glm::dvec3(mesh.origin[0] - centre.x, mesh.origin[1] - centre.y, mesh.origin[2] - centre.z);
}

// Shirley-Tuchman classification of one tetrahedron. Writes 5 vertices (slot 0 = the thick
// vertex) and 12 indices (unused triangles degenerate). Returns the number of real triangles.
// `local` is the tetrahedron's index within its mesh (the ray variant's storage buffer range is
// bound per mesh), `global` its index in the frame's buffers (for the vertex indices).
// Positions are taken relative to the frame's centre (in double; shift = mesh_shift) and `vp` is
// the camera's view-projection in those coordinates (see GlRenderer::render).
int classify_tet(const ThickTetMesh& mesh, std::size_t tet_index, const glm::dvec3& shift,
                 const glm::dmat4& vp, std::uint32_t local, std::uint32_t global, PtVertex* verts,
                 std::uint32_t* idx);

// One corner of a covering triangle (PtPath::cpu_covering_triangle, pt_covering.vert.glsl): its
// NDC position and the ray parameter there at the planes of the tetrahedron's four faces (the
// only values interpolated), and, the same at every corner (flat), the rates d lambda_i / ds of
// its barycentric coordinates along the rays (> 0: the faces a ray enters by), t and tau dt at
// its vertices (dt times the world length of a unit of the ray parameter).
struct CoverVertex {
  float ndc[3];
  float face[4];
  float rate[4];
  float t[4], dt[4];
};
static_assert(sizeof(CoverVertex) == 76);

// At most this many corners per tetrahedron: two triangles over a quadrilateral silhouette.
constexpr int kCoverVerticesPerTet = 6;

// A tetrahedron's four vertices for cover_tet: NDC positions (orthographic camera: w = 1), t and
// dt.
struct CoverInput {
  glm::dvec3 ndc[4];
  double t[4], dt[4];
};

// The triangles over one tetrahedron's silhouette, written to `out` (kCoverVerticesPerTet room);
// returns the number of corners written (0, 3 or 6). A triangle silhouette is its own triangle; a
// quadrilateral is one triangle around it (the geometry shader's; its pixels outside the
// silhouette get an empty segment) unless that triangle's area outside the quadrilateral exceeds
// `split_area` (NDC units squared), then two triangles along a diagonal. dt_scale = tau x the world
// length of a unit of NDC depth along the rays. The decisions are the geometry shader's, from the
// affine dependence of the four screen points, in double.
int cover_tet(const CoverInput& in, double dt_scale, double split_area, CoverVertex* out);

// Barycentric rows of one tetrahedron (double, then float) for the ray variant, as functions of
// the position relative to the frame's centre (shift = mesh_shift).
void ray_tet(const ThickTetMesh& mesh, std::size_t tet_index, const glm::dvec3& shift,
             RayTet& out);

}  // namespace tviv::render::gl
