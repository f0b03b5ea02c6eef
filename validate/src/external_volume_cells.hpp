#pragma once
// Point location on a curvilinear or tetrahedral data grid, for the 3D checks of volumes another
// program wrote (external_volume.hpp). A vertex of such a volume carries no key, so where it is
// on the grid is recovered from its coordinates:
//   Node  within rounding of a grid node (bitwise equal, or each coordinate within
//         kPositionUlps * roundoff * 2 |x_c| of it),
//   Edge  within rounding of a grid edge (each coordinate within kPositionUlps * roundoff *
//         (|a_c| + |b_c|) of its projection on the segment ab: how far a lerp stored in the file's
//         precision can be from the segment), with its parameter s from the lower node,
//   Cell  inside a cell (a tetrahedron: barycentric coordinates; a curvilinear hexahedron: the
//         trilinear map inverted by Newton's method), taking the cell it is least outside of
//         (a point on a face shared by two cells is rounded into one or the other; the field is
//         continuous across the face, so either gives the same value to rounding), refused when
//         it is outside every cell by more than kOutsideSlack of a cell's parameter range.
// These recognitions are numerical (the file's coordinates are rounded), each with the bound
// above; what follows from them is decided exactly: a triangle is on the grid's boundary when the
// grid nodes its three sites name all belong to one boundary face of the grid (a combinatorial
// test), and orientations are exact orient3d on the stored or the table's positions.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

#include "tviv/core/grid.hpp"

namespace tviv::detail {

// Slack in a cell's parameters (barycentric or trilinear, range [0, 1]) for a point on its
// boundary stored rounded: far above rounding (1e-16..1e-7 in Float32 files), far below any real
// miss of the grid.
inline constexpr double kOutsideSlack = 1e-6;

struct GridSite {
  enum class Kind { Node, Edge, Cell } kind = Kind::Cell;
  std::int64_t a = -1, b = -1;  // Node: a; Edge: its ends, a < b
  double s = 0;                 // Edge: parameter from a
  std::int64_t cell = -1;       // a cell containing the point
  std::array<double, 8> w{};    // Cell: interpolation weights of the cell's corners
};

class CellLocator {
 public:
  // `roundoff`: the unit roundoff of the volume's stored coordinates (coordinate_roundoff).
  CellLocator(const Grid& grid, std::span<const double> values, double roundoff);
  // nullopt when p is in no cell.
  std::optional<GridSite> locate(const Vec3& p) const;
  // The field at p (on its site) and the tolerance for it: the stored point may be off the exact
  // one by the rounding bound above, which moves f by at most the cell's (or edge's) value range
  // times that distance over the cell's (edge's) shortest edge, doubled; plus the interpolation's
  // own rounding.
  std::pair<double, double> value(const GridSite& site, const Vec3& p) const;
  // Where a cell table puts the vertex: an edge's middle, the node, or p itself.
  Vec3 table_position(const GridSite& site, const Vec3& p) const;
  // All three sites' nodes on one boundary face of the grid (a Cell site is on none).
  bool on_boundary(const std::array<const GridSite*, 3>& sites) const;

 private:
  std::vector<Vec3> pos_;
  std::span<const double> f_;
  double roundoff_;
  int corners_;  // 8 or 4
  std::vector<std::int64_t> cell_nodes_;
  std::vector<std::array<Vec3, 2>> cell_box_;
  // Uniform bins over the grid's bounds, each listing the cells whose box meets it.
  std::array<Vec3, 2> bounds_;
  Index3 bins_{1, 1, 1};
  std::vector<std::vector<std::uint32_t>> bin_cells_;
  // Boundary faces (3 or 4 node ids, sorted; -1 padded) and, per boundary node, its faces.
  std::vector<std::array<std::int64_t, 4>> faces_;
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> node_faces_;

  const std::int64_t* nodes_of(std::int64_t cell) const {
    return cell_nodes_.data() + cell * corners_;
  }
  std::size_t bin_of(const Vec3& p) const;
  double snap_bound(double a, double b) const;
};

}  // namespace tviv::detail
