#pragma once
// The three kinds of spatial grid the paper covers. Every kind exposes nodes (points) and cells
// (hexahedra or tetrahedra) through the same free functions, so extraction can iterate
// "spatial cell x time interval" without caring which kind it has.
//
// Hexahedron vertex order (regular and curvilinear): vertex i of a cell has offset bit j of i
// along axis j, i.e. vertex i = node (x + (i&1), y + ((i>>1)&1), z + ((i>>2)&1)). This is the
// same convention as the cube polytopes of the lookup tables, so cell vertex i is table vertex i.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace tviv {

using Vec3 = std::array<double, 3>;
using Index3 = std::array<std::int64_t, 3>;

struct RegularGrid {
  Index3 dims{0, 0, 0};  // nodes per axis
  Vec3 origin{0, 0, 0};
  Vec3 spacing{1, 1, 1};
  bool operator==(const RegularGrid&) const = default;
};

struct CurvilinearGrid {
  Index3 dims{0, 0, 0};     // nodes per axis
  std::vector<Vec3> points;  // x fastest, then y, then z
  bool operator==(const CurvilinearGrid&) const = default;
};

struct TetrahedralGrid {
  std::vector<Vec3> points;
  std::vector<std::array<std::int64_t, 4>> tets;
  bool operator==(const TetrahedralGrid&) const = default;
};

using Grid = std::variant<RegularGrid, CurvilinearGrid, TetrahedralGrid>;

enum class GridKind { Regular, Curvilinear, Tetrahedral };
enum class CellKind { Hexahedron, Tetrahedron };

GridKind grid_kind(const Grid& grid);
std::string grid_kind_name(GridKind kind);  // "regular", "curvilinear", "tetrahedral"
CellKind cell_kind(const Grid& grid);
int cell_vertex_count(CellKind kind);  // 8 or 4

std::int64_t node_count(const Grid& grid);
std::int64_t cell_count(const Grid& grid);
Vec3 node_position(const Grid& grid, std::int64_t node);

// Writes the node ids of `cell` into `out` (size 8 for hexahedra, 4 for tetrahedra) in the
// table vertex order documented above.
void cell_nodes(const Grid& grid, std::int64_t cell, std::span<std::int64_t> out);

// Node index of (i, j, k) on a structured grid with node dims `dims`.
inline std::int64_t structured_node(const Index3& dims, std::int64_t i, std::int64_t j,
                                    std::int64_t k) {
  return i + dims[0] * (j + dims[1] * k);
}

// Positions relative to an origin (the meshes' `origin`, meshes.hpp). Extraction stores
// p - origin so that a grid far from (0, 0, 0) keeps the precision of its cell size: at
// x = 2^30 a double's unit of rounding is 2^-22, against cells of size ~1.
// position_origin: a regular grid's own origin; on curvilinear and tetrahedral grids, per axis,
// the box's minimum when every node lies in [min, 2 min] (min > 0), its maximum when every node
// lies in [2 max, max] (max < 0), else 0. Either way node - origin is exact (Sterbenz), so the
// grid is translated exactly and every exact decision on node positions (orient3d) is the
// same on relative positions; where the box comes close to 0 nothing is gained and 0 is kept.
Vec3 position_origin(const Grid& grid);
// node_position(grid, node) - origin. For origin == position_origin(grid) this is computed
// without rounding the absolute position first: index * spacing on a regular grid, the exact
// difference on the others; for any other origin, the rounded difference.
Vec3 relative_node_position(const Grid& grid, std::int64_t node, const Vec3& origin);

// Axis-aligned bounds of all nodes: {min, max}.
std::array<Vec3, 2> grid_bounds(const Grid& grid);
// The same bounds in positions relative to `origin`, as relative_node_position gives them.
std::array<Vec3, 2> relative_grid_bounds(const Grid& grid, const Vec3& origin);

// Structured dims, or {node_count, 1, 1} for a tetrahedral grid (for reports).
Index3 grid_dims(const Grid& grid);

// Checks the grid's own consistency (dims positive and their product representable, point count
// matching dims, tet indices in range); throws InputError naming `source` otherwise.
void check_grid(const Grid& grid, const std::string& source);

// Product of dims as a node count, or throws InputError if it overflows int64 or exceeds
// `limit` values (a defence against absurd headers).
std::int64_t checked_node_count(const Index3& dims, const std::string& source,
                                std::int64_t limit = std::int64_t{1} << 34);

}  // namespace tviv
