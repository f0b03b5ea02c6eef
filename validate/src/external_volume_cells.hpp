#pragma once
// Point location on a curvilinear or tetrahedral data grid, for the 3D checks of volumes another
// program wrote (external_volume.hpp). A vertex of such a volume carries no key, so where it is
// on the grid is recovered from its coordinates:
//   Node  within rounding of a grid node: at most sqrt(3) * kPositionUlps * roundoff * 2 |x|inf
//         from it (Euclidean),
//   Edge  within rounding of a grid edge: at most sqrt(3) * kPositionUlps * roundoff *
//         (|a|inf + |b|inf) from the segment ab (how far a lerp stored in the file's precision can
//         be from it; bounded with the largest coordinate, because rounding of the large
//         coordinates moves the projection along the edge, and so the small ones too: the
//         combustor's crossings near y = 0 are off by 1.6e-6 of their y), with its parameter s,
//   Diagonal  (hexahedral grids) within the same rounding of a face diagonal, after no edge or
//         node matched: where a clip of already-cut or tetrahedralised cells puts crossings (VTK's
//         second vtkTableBasedClipDataSet cuts the first one's wedges and pyramids along their
//         edges, which include face diagonals), valued linearly along the diagonal as that clip
//         did (the trilinear field differs there unless f00 + f11 = f10 + f01 on the face),
//   Cell  inside a cell (a tetrahedron: barycentric coordinates; a curvilinear hexahedron: the
//         trilinear map inverted by Newton's method), taking the cell it is least outside of
//         (a point on a face shared by two cells is rounded into one or the other; the field is
//         continuous across the face, so either gives the same value to rounding), refused when
//         it is outside every cell by more than kOutsideSlack plus the rounding distance over
//         the cell's shortest edge, in the cell's parameters.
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
  enum class Kind { Node, Edge, Diagonal, Cell } kind = Kind::Cell;
  std::int64_t a = -1, b = -1;  // Node: a; Edge, Diagonal: its ends, a < b
  double s = 0;                 // Edge, Diagonal: parameter from a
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
  // How far a point stored at this precision can be from the exact one, for coordinates of
  // magnitude up to `scale` (the sum of the infinity norms of the points a lerp combines).
  double rounding_distance(double scale) const;
  double shortest_edge(std::int64_t cell) const;
};

}  // namespace tviv::detail
