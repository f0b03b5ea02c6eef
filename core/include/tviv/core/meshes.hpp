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

// The 4D interval volume: 4-simplices over points (x, y, z, t), positively oriented.
struct SimplexMesh4 {
  std::vector<std::array<double, 4>> points;
  std::vector<VertexKey> keys;                         // one per point
  std::vector<double> values;                          // f at each point (alpha/beta/node value)
  std::vector<std::array<std::uint32_t, 5>> simplices;
  std::vector<std::uint64_t> simplex_cell;             // space-time cell each simplex came from
};

// A 3D tetrahedral mesh (slices, boundary interval volumes).
struct TetMesh3 {
  std::vector<std::array<double, 3>> points;
  std::vector<double> t;  // time at each point
  std::vector<double> f;  // field value at each point
  std::vector<std::array<std::uint32_t, 4>> tets;
};

// A triangle mesh in 3D (surface boundaries) or a tetrahedral 3-manifold in 4D (time-varying
// isosurfaces) share this form with dimension-sized cells.
struct TriMesh3 {
  std::vector<std::array<double, 3>> points;
  std::vector<double> t;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<double> f;  // field value at each point (added by extraction; may be empty)
};

struct TetMesh4 {  // 3-simplices embedded in (x, y, z, t): the time-varying isosurfaces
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
  std::vector<std::array<double, 3>> points;
  std::vector<double> t;
  std::vector<double> dt;
  std::vector<std::array<std::uint32_t, 4>> tets;
  std::vector<std::uint8_t> tet_class;   // projection class code of the source 4-simplex
  std::vector<std::uint32_t> tet_source;  // index of the source 4-simplex
};

}  // namespace tviv
