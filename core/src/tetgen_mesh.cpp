// Tetrahedral meshes of simple shapes made with TetGen (a quality, volume-bounded mesh of a
// piecewise linear complex). The inputs are our own closed, non-intersecting surfaces, so
// TetGen's fatal error paths (see DESIGN.md section 8) are not reachable from user input here.
#include <tetgen.h>

#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <string>
#include <vector>

#include "tviv/core/error.hpp"
#include "tviv/core/synthetic.hpp"

namespace tviv {

namespace {

struct Surface {
  std::vector<Vec3> points;
  std::vector<std::vector<int>> polygons;  // one polygon per facet
};

Surface unit_box() {
  Surface s;
  for (int i = 0; i < 8; ++i) s.points.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  s.polygons = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  return s;
}

// Icosahedron subdivided twice and pushed to the unit sphere (320 triangles).
Surface unit_sphere() {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  Surface s;
  s.points = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
              {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  std::vector<std::array<int, 3>> tris = {
      {0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
      {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  auto normalize = [](Vec3 p) {
    const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return Vec3{p[0] / n, p[1] / n, p[2] / n};
  };
  for (Vec3& p : s.points) p = normalize(p);
  for (int level = 0; level < 2; ++level) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      if (auto it = mid.find(key); it != mid.end()) return it->second;
      const Vec3& p = s.points[a];
      const Vec3& q = s.points[b];
      s.points.push_back(normalize({p[0] + q[0], p[1] + q[1], p[2] + q[2]}));
      return mid[key] = static_cast<int>(s.points.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& t : tris) {
      const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({t[1], bc, ab});
      next.push_back({t[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    tris = std::move(next);
  }
  for (const auto& t : tris) s.polygons.push_back({t[0], t[1], t[2]});
  return s;
}

}  // namespace

TetrahedralGrid tetgen_mesh(const std::string& shape, double max_volume) {
  if (!(max_volume > 0) || !std::isfinite(max_volume))
    throw InputError("tetgen:" + shape, "max volume", "must be positive");
  Surface surface;
  if (shape == "box") surface = unit_box();
  else if (shape == "sphere") surface = unit_sphere();
  else throw InputError("tetgen:" + shape, "", "unknown shape; known: box, sphere");

  tetgenio in, out;  // tetgenio frees its arrays with delete[]
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(surface.points.size());
  in.pointlist = new REAL[3 * surface.points.size()];
  for (std::size_t i = 0; i < surface.points.size(); ++i)
    for (int a = 0; a < 3; ++a) in.pointlist[3 * i + a] = surface.points[i][a];
  in.numberoffacets = static_cast<int>(surface.polygons.size());
  in.facetlist = new tetgenio::facet[surface.polygons.size()];
  for (std::size_t f = 0; f < surface.polygons.size(); ++f) {
    tetgenio::facet& facet = in.facetlist[f];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    const auto& poly = surface.polygons[f];
    facet.polygonlist[0].numberofvertices = static_cast<int>(poly.size());
    facet.polygonlist[0].vertexlist = new int[poly.size()];
    for (std::size_t v = 0; v < poly.size(); ++v) facet.polygonlist[0].vertexlist[v] = poly[v];
  }
  // p: mesh the PLC; q1.414: radius-edge quality bound; a: volume bound; Q: quiet.
  std::string switches = "pq1.414a" + std::to_string(max_volume) + "Q";
  tetrahedralize(switches.data(), &in, &out);

  TetrahedralGrid grid;
  grid.points.resize(static_cast<std::size_t>(out.numberofpoints));
  for (int i = 0; i < out.numberofpoints; ++i)
    grid.points[i] = {out.pointlist[3 * i], out.pointlist[3 * i + 1], out.pointlist[3 * i + 2]};
  grid.tets.resize(static_cast<std::size_t>(out.numberoftetrahedra));
  for (int c = 0; c < out.numberoftetrahedra; ++c)
    for (int v = 0; v < 4; ++v) grid.tets[c][v] = out.tetrahedronlist[c * out.numberofcorners + v];
  // Orient every tetrahedron positively (det(p1 - p0, p2 - p0, p3 - p0) > 0). TetGen's quality
  // tets are far from flat, so the sign of the double determinant is reliable here.
  for (auto& tet : grid.tets) {
    const Vec3 &p0 = grid.points[tet[0]], &p1 = grid.points[tet[1]], &p2 = grid.points[tet[2]],
               &p3 = grid.points[tet[3]];
    const Vec3 a{p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    const Vec3 b{p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    const Vec3 c{p3[0] - p0[0], p3[1] - p0[1], p3[2] - p0[2]};
    const double det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                       a[2] * (b[0] * c[1] - b[1] * c[0]);
    if (det < 0) std::swap(tet[2], tet[3]);
  }
  return grid;
}

}  // namespace tviv
