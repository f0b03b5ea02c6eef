#pragma once
// The meshes passed between pipeline stages. They live in core so that every stage (geometry,
// render, validate) depends on core alone for its inputs and outputs.
#include <array>
#include <cstdint>
#include <vector>

namespace tviv {

// A space-time node: spatial node n at time step k has id n + k * node_count(grid).
using SpaceTimeNode = std::uint64_t;

// Global identity of an extracted vertex, independent of the cell that made it, so that
// neighbouring cells share vertices exactly (no coordinate welding):
//  - a == b: the space-time grid node a, inside the interval (level unused, 0);
//  - a <  b: the point on space-time grid edge (a, b) where f = alpha (level 0) or beta (level 1).
struct VertexKey {
  SpaceTimeNode a = 0;
  SpaceTimeNode b = 0;
  std::uint8_t level = 0;
  bool is_node() const { return a == b; }
  friend bool operator==(const VertexKey&, const VertexKey&) = default;
  friend auto operator<=>(const VertexKey&, const VertexKey&) = default;
};

// Positions: every mesh below stores its spatial coordinates RELATIVE to its `origin`; the
// world position of point i is origin + points[i] (time is absolute). Extraction sets origin =
// position_origin(grid) (grid.hpp), so a grid far from (0, 0, 0) keeps the precision of its
// cell size; meshes derived from another (slices, boundary pieces, the projection) keep its
// origin. Everything translation-invariant (volumes, orientations, dt) works on the relative
// positions directly; writers and renderers add the origin in double, and anything that
// compares positions with grid coordinates or a field given in world coordinates must account
// for it. The default origin (0, 0, 0) makes relative and world positions the same.
using MeshOrigin = std::array<double, 3>;

// The 4D interval volume: 4-simplices over points (x, y, z, t), positively oriented.
struct SimplexMesh4 {
  MeshOrigin origin{0, 0, 0};
  std::vector<std::array<double, 4>> points;
  std::vector<VertexKey> keys;                         // one per point
  std::vector<double> values;                          // f at each point (alpha/beta/node value)
  std::vector<std::array<std::uint32_t, 5>> simplices;
  std::vector<std::uint64_t> simplex_cell;             // space-time cell each simplex came from
};

// A 3D tetrahedral mesh (slices, boundary interval volumes).
struct TetMesh3 {
  MeshOrigin origin{0, 0, 0};
  std::vector<std::array<double, 3>> points;
  std::vector<double> t;  // time at each point
  std::vector<double> f;  // field value at each point
  std::vector<std::array<std::uint32_t, 4>> tets;
};

// A triangle mesh in 3D (surface boundaries) or a tetrahedral 3-manifold in 4D (time-varying
// isosurfaces) share this form with dimension-sized cells.
struct TriMesh3 {
  MeshOrigin origin{0, 0, 0};
  std::vector<std::array<double, 3>> points;
  std::vector<double> t;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<double> f;  // field value at each point (added by extraction; may be empty)
};

struct TetMesh4 {  // 3-simplices embedded in (x, y, z, t): the time-varying isosurfaces
  MeshOrigin origin{0, 0, 0};
  std::vector<std::array<double, 4>> points;
  std::vector<std::array<std::uint32_t, 4>> tets;
  std::vector<double> f;  // field value at each point (added by extraction; may be empty)
};

// Projected 4-simplices: tetrahedra in 3D carrying, per vertex, the time t and the thickness dt
// (length of the fibre along the projection direction). This is what the renderer draws.
// dt is SIGNED (geometry/project.hpp): positive under positively oriented 4-simplices, negative
// under inverted ones, so that summed dt over overlapping tetrahedra is the right thickness;
// tetrahedra are positively oriented in 3D. tet_class is the ProjectionClass code
// (0 flat, 1 = class 1, 2 = class 2, 3 = 3(a), 4 = 3(b), 5 = class 4, 6 = class 5).
struct ThickTetMesh {
  MeshOrigin origin{0, 0, 0};
  std::vector<std::array<double, 3>> points;
  std::vector<double> t;
  std::vector<double> dt;
  // f at each point: the input point's value; at R the mean of f at the fibre's two ends, each
  // the Radon-weighted mean of its side's values (as t at R; project.hpp). Empty when the
  // projected simplices carried no values.
  std::vector<double> f;
  std::vector<std::array<std::uint32_t, 4>> tets;
  std::vector<std::uint8_t> tet_class;   // ProjectionClass code of the source 4-simplex (enum value;
                                         // paper_class_number() gives the paper's number)
  std::vector<std::uint32_t> tet_source;  // index of the source 4-simplex
};

// origin + p in double: a point's world position (spatial part).
template <std::size_t N>
std::array<double, 3> world_position(const MeshOrigin& origin, const std::array<double, N>& p) {
  static_assert(N >= 3);
  return {origin[0] + p[0], origin[1] + p[1], origin[2] + p[2]};
}

// Every point's world position (for writers; the time coordinate of 4D points is dropped).
template <class Mesh>
std::vector<std::array<double, 3>> world_points(const Mesh& mesh) {
  std::vector<std::array<double, 3>> out;
  out.reserve(mesh.points.size());
  for (const auto& p : mesh.points) out.push_back(world_position(mesh.origin, p));
  return out;
}

}  // namespace tviv
