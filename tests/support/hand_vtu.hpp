#pragma once
// A small tetrahedral 3D interval volume written by hand in VTK's XML format (from the format's
// documentation, not by tviv's writers), and the data it is the interval volume of: what a file
// from another program looks like to `tviv validate --volume`.
#include <array>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tviv/core/grid.hpp"

namespace tviv::test {

// The data: f = x on a 3 x 2 x 2 grid over [0, 2] x [0, 1] x [0, 1]; [0.5, 1.5] is the box
// [0.5, 1.5] x [0, 1]^2, which the hand-written file below fills with 2 x 5 tetrahedra.
inline RegularGrid slab_grid() {
  RegularGrid g;
  g.dims = {3, 2, 2};
  return g;
}
inline std::vector<double> slab_values() {
  std::vector<double> f;
  const RegularGrid g = slab_grid();
  for (std::int64_t i = 0; i < node_count(g); ++i) f.push_back(node_position(g, i)[0]);
  return f;
}

inline double signed_volume6(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
         u[2] * (v[0] * w[1] - v[1] * w[0]);
}

struct HandMesh {
  std::vector<Vec3> points;
  std::vector<std::array<int, 4>> tets;
};

// Two boxes [0.5, 1] and [1, 1.5] (x) times [0, 1]^2, each cut into 5 positive tetrahedra
// (corner tets around the alternating diagonal tetrahedron), mirrored so shared faces match.
inline HandMesh slab_mesh() {
  HandMesh m;
  const double xs[3] = {0.5, 1.0, 1.5};
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) m.points.push_back({xs[i], double(j), double(k)});
  auto P = [](int i, int j, int k) { return i + 3 * (j + 2 * k); };
  for (int box = 0; box < 2; ++box) {
    int c[8];
    for (int v = 0; v < 8; ++v) c[v] = P(box + (v & 1), v >> 1 & 1, v >> 2 & 1);
    // Even box: diagonal tet 0,3,5,6; odd box: 1,2,4,7 (the face x = 1 is cut the same way).
    const int even[5][4] = {{0, 1, 3, 5}, {0, 3, 2, 6}, {0, 5, 6, 4}, {3, 5, 6, 7}, {0, 3, 6, 5}};
    const int odd[5][4] = {{1, 0, 2, 4}, {1, 3, 2, 7}, {1, 4, 7, 5}, {2, 4, 6, 7}, {1, 2, 4, 7}};
    for (const auto& t : box == 0 ? even : odd) {
      std::array<int, 4> tet{c[t[0]], c[t[1]], c[t[2]], c[t[3]]};
      const auto& a = m.points[tet[0]];
      const auto& b = m.points[tet[1]];
      const auto& d = m.points[tet[2]];
      const auto& e = m.points[tet[3]];
      if (signed_volume6(a, b, d, e) < 0) std::swap(tet[2], tet[3]);
      m.tets.push_back(tet);
    }
  }
  return m;
}

// VTK XML UnstructuredGrid, ascii, Float32 points (as VTK writes float data), written from the
// file format's documentation.
inline std::string vtu_text(const HandMesh& m, int cell_type = 10) {
  std::ostringstream os;
  os.precision(9);
  os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
        "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\""
     << m.points.size() << "\" NumberOfCells=\"" << m.tets.size() << "\">\n<Points>\n"
     << "<DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& p : m.points) os << p[0] << " " << p[1] << " " << p[2] << "\n";
  os << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" "
        "format=\"ascii\">\n";
  for (const auto& t : m.tets) os << t[0] << " " << t[1] << " " << t[2] << " " << t[3] << "\n";
  os << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < m.tets.size(); ++c) os << 4 * (c + 1) << " ";
  os << "\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < m.tets.size(); ++c) os << cell_type << " ";
  os << "\n</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return os.str();
}

// The same mesh as a legacy VTK file (ASCII, DataFile Version 4.2 layout: CELLS n size with a
// count before each cell's indices).
inline std::string vtk_legacy_text(const HandMesh& m) {
  std::ostringstream os;
  os.precision(9);
  os << "# vtk DataFile Version 4.2\nhand-written interval volume\nASCII\nDATASET UNSTRUCTURED_GRID\n"
     << "POINTS " << m.points.size() << " float\n";
  for (const auto& p : m.points) os << p[0] << " " << p[1] << " " << p[2] << "\n";
  os << "CELLS " << m.tets.size() << " " << 5 * m.tets.size() << "\n";
  for (const auto& t : m.tets) os << "4 " << t[0] << " " << t[1] << " " << t[2] << " " << t[3] << "\n";
  os << "CELL_TYPES " << m.tets.size() << "\n";
  for (std::size_t c = 0; c < m.tets.size(); ++c) os << "10\n";
  return os.str();
}

}  // namespace tviv::test
