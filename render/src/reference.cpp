#include "tviv/render/reference.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tviv::render {
namespace {

constexpr int kTile = 16;

struct TetRows {
  double row[4][4];  // barycentric coordinate i = row[i] . (p, 1)
  double t[4], dt[4];
  bool flat = false;
};

// World position of mesh point i, origin + p in double (meshes.hpp). The reference works in world
// coordinates throughout (its rays start at the camera's eye), so a mesh far from (0, 0, 0) is
// rounded here to the world's precision, as it was before meshes had an origin.
template <class Mesh>
glm::dvec3 world_point(const Mesh& mesh, std::uint32_t i) {
  const auto w = world_position(mesh.origin, mesh.points[i]);
  return glm::dvec3(w[0], w[1], w[2]);
}

TetRows tet_rows(const ThickTetMesh& mesh, std::size_t k) {
  TetRows r;
  const auto& tet = mesh.tets[k];
  glm::dvec3 v[4];
  for (int i = 0; i < 4; ++i) {
    v[i] = world_point(mesh, tet[i]);
    r.t[i] = mesh.t[tet[i]];
    r.dt[i] = mesh.dt[tet[i]];
  }
  const glm::dmat3 m(v[1] - v[0], v[2] - v[0], v[3] - v[0]);
  if (glm::determinant(m) == 0.0) {
    r.flat = true;
    return r;
  }
  const glm::dmat3 inv = glm::inverse(m);
  double s[4] = {0, 0, 0, 0};
  for (int i = 1; i < 4; ++i) {
    const glm::dvec3 row(inv[0][i - 1], inv[1][i - 1], inv[2][i - 1]);
    r.row[i][0] = row.x, r.row[i][1] = row.y, r.row[i][2] = row.z;
    r.row[i][3] = -glm::dot(row, v[0]);
    for (int c = 0; c < 4; ++c) s[c] += r.row[i][c];
  }
  for (int c = 0; c < 3; ++c) r.row[0][c] = -s[c];
  r.row[0][3] = 1.0 - s[3];
  return r;
}

// tau * integral over s in [0, len] of c(t(s)) dt(s) and of dt(s), with t, dt linear from
// (t0, dt0) to (t1, dt1): split where t crosses a knot of the colour map, Simpson on each piece
// (exact: the integrand is a product of two linear functions there).
void integrate_segment(const ColorMap& map, double tau, double len, double t0, double t1,
                       double dt0, double dt1, double out[4]) {
  out[3] = tau * len * 0.5 * (dt0 + dt1);
  double cuts[20];
  int n = 0;
  cuts[n++] = 0.0;
  if (t1 != t0)
    for (double k : map.times) {
      const double u = (k - t0) / (t1 - t0);
      if (u > 0.0 && u < 1.0 && n < 19) cuts[n++] = u;
    }
  cuts[n++] = 1.0;
  std::sort(cuts, cuts + n);
  double col[3] = {0, 0, 0};
  for (int i = 0; i + 1 < n; ++i) {
    const double ua = cuts[i], ub = cuts[i + 1], um = 0.5 * (ua + ub);
    const auto c_a = map.at(t0 + ua * (t1 - t0)), c_m = map.at(t0 + um * (t1 - t0)),
               c_b = map.at(t0 + ub * (t1 - t0));
    const double d_a = dt0 + ua * (dt1 - dt0), d_m = dt0 + um * (dt1 - dt0),
                 d_b = dt0 + ub * (dt1 - dt0);
    for (int c = 0; c < 3; ++c)
      col[c] += (ub - ua) * (c_a[c] * d_a + 4.0 * c_m[c] * d_m + c_b[c] * d_b) / 6.0;
  }
  for (int c = 0; c < 3; ++c) out[c] = tau * len * col[c];
}

// Pixel rectangle covered by the screen projection of points (inclusive bounds), or false when
// outside the view or behind the eye.
bool pixel_bounds(const glm::dmat4& vp, const Camera& cam, const glm::dvec3* p, int n, int& x0,
                  int& y0, int& x1, int& y1) {
  double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
  for (int i = 0; i < n; ++i) {
    const glm::dvec4 c = vp * glm::dvec4(p[i], 1.0);
    if (!(c.w > 0)) return false;
    const double wx = (c.x / c.w * 0.5 + 0.5) * cam.width;
    const double wy = (c.y / c.w * 0.5 + 0.5) * cam.height;
    lo_x = std::min(lo_x, wx), hi_x = std::max(hi_x, wx);
    lo_y = std::min(lo_y, wy), hi_y = std::max(hi_y, wy);
  }
  // Pixel x covers centre x + 0.5; rows count from the top.
  x0 = std::max(0, int(std::floor(lo_x - 0.5)));
  x1 = std::min(cam.width - 1, int(std::ceil(hi_x - 0.5)));
  const int wy0 = std::max(0, int(std::floor(lo_y - 0.5)));
  const int wy1 = std::min(cam.height - 1, int(std::ceil(hi_y - 0.5)));
  if (x0 > x1 || wy0 > wy1) return false;
  y0 = cam.height - 1 - wy1;
  y1 = cam.height - 1 - wy0;
  return true;
}

// Which tetrahedra and triangles a pixel's ray meets is decided exactly, with a tie rule for rays
// that lie in a face or pass through an edge or a vertex: the ray's line L through O and E
// (= O + direction, both doubles; one line per pixel for every primitive) is translated by
// eps (U - O) + eps^2 (V - O) for infinitesimal eps (simulation of simplicity; U - O and V - O
// are the screen axes, so the three directions are independent). The translated line is in
// general position with respect to every edge not parallel to L, so it crosses the interior of
// exactly one of the tetrahedra that share a face, edge or vertex on L: a ray through a shared
// face is counted once, never twice or not at all. The sign of the translated line against an
// edge (p, q) is orientation(O, E, p, q), else its eps term -det[E - O, U - O, q - p], else the
// eps^2 term -det[E - O, V - O, q - p]; all exact (CGAL's filtered orientation; exact rationals
// for the rare perturbation terms). Lengths and values are then floating point.
struct PixelLine {
  CGAL::Epick::Point_3 o, e, u, v;
};
using CgalPoint = CGAL::Epick::Point_3;

CgalPoint cgal_point(const std::array<double, 3>& p) { return {p[0], p[1], p[2]}; }
CgalPoint cgal_point(const glm::dvec3& p) { return {p.x, p.y, p.z}; }

int perturbation_sign(const PixelLine& l, const CgalPoint& w, const CgalPoint& p,
                      const CgalPoint& q) {
  using Q = CGAL::Exact_rational;
  const Q a[3] = {Q(l.e.x()) - Q(l.o.x()), Q(l.e.y()) - Q(l.o.y()), Q(l.e.z()) - Q(l.o.z())};
  const Q b[3] = {Q(w.x()) - Q(l.o.x()), Q(w.y()) - Q(l.o.y()), Q(w.z()) - Q(l.o.z())};
  const Q c[3] = {Q(q.x()) - Q(p.x()), Q(q.y()) - Q(p.y()), Q(q.z()) - Q(p.z())};
  const Q det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                a[2] * (b[0] * c[1] - b[1] * c[0]);
  return -CGAL::sign(det);
}

// Side of the perturbed line against the directed edge (p, q): +1, -1, or 0 when the edge is
// parallel to the line (it projects to a point; the faces through it project to segments).
int line_side(const PixelLine& l, const CgalPoint& p, const CgalPoint& q) {
  const int s = CGAL::orientation(l.o, l.e, p, q);
  if (s != 0) return s;
  if (const int s1 = perturbation_sign(l, l.u, p, q); s1 != 0) return s1;
  return perturbation_sign(l, l.v, p, q);
}

// Does the perturbed line cross the interior of triangle (a, b, c)? Exactly when its sides
// against the three edges, taken around the triangle, agree.
bool crosses_triangle(int ab, int bc, int ca) { return ab != 0 && ab == bc && bc == ca; }

// Does the perturbed line cross the interior of the tetrahedron? It does exactly when it
// crosses a face (then it crosses two).
bool crosses_tet(const PixelLine& l, const CgalPoint p[4]) {
  int side[4][4];
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      side[i][j] = line_side(l, p[i], p[j]);
      side[j][i] = -side[i][j];
    }
  static constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  for (const auto& f : kFaces)
    if (crosses_triangle(side[f[0]][f[1]], side[f[1]][f[2]], side[f[2]][f[0]])) return true;
  return false;
}

PixelLine pixel_line(const Ray& ray, const glm::dvec3& right, const glm::dvec3& up) {
  const glm::dvec3 e = ray.origin + ray.direction, u = ray.origin + right, v = ray.origin + up;
  return {{ray.origin.x, ray.origin.y, ray.origin.z}, {e.x, e.y, e.z}, {u.x, u.y, u.z},
          {v.x, v.y, v.z}};
}

struct Prim {  // a tetrahedron or a triangle binned to tiles
  int kind;  // 0 tet, 1 triangle
  std::uint32_t item, index;
  int x0, y0, x1, y1;
};

}  // namespace

ImageF render_reference(const DrawList& list, const Camera& cam) {
  const int W = cam.width, H = cam.height;
  const glm::dmat4 vp = cam.view_proj();
  const glm::dmat4 inv = glm::inverse(vp);
  const bool ignore_dt = list.variant == PtVariant::plain;
  const bool maximum = list.compositing == Compositing::maximum;
  const glm::dvec3 fwd = cam.forward();
  const glm::dvec3 screen_right = glm::normalize(glm::cross(fwd, cam.up));
  const glm::dvec3 screen_up = glm::cross(screen_right, fwd);

  // Precompute per-primitive data and pixel bounds; bin into tiles in a fixed order.
  // Pixel bounds first; the barycentric rows only for tetrahedra that cover a pixel centre (a
  // small image, such as the auto tau estimate, skips most of them).
  std::vector<Prim> prims;
  for (std::size_t v = 0; v < list.volumes.size(); ++v) {
    const ThickTetMesh& mesh = *list.volumes[v].mesh;
    if (mesh.t.size() != mesh.points.size() || mesh.dt.size() != mesh.points.size())
      throw std::invalid_argument("ThickTetMesh: t and dt need one value per point");
    std::vector<Prim> local(mesh.tets.size());
    tbb::parallel_for(std::size_t(0), mesh.tets.size(), [&](std::size_t k) {
      glm::dvec3 p[4];
      for (int i = 0; i < 4; ++i) p[i] = world_point(mesh, mesh.tets[k][i]);
      Prim pr{0, std::uint32_t(v), std::uint32_t(k), 0, 0, -1, -1};
      if (!pixel_bounds(vp, cam, p, 4, pr.x0, pr.y0, pr.x1, pr.y1)) pr.x1 = -1;
      local[k] = pr;
    });
    for (const Prim& pr : local)
      if (pr.x1 >= pr.x0) prims.push_back(pr);
  }
  std::vector<TetRows> rows(prims.size());
  tbb::parallel_for(std::size_t(0), prims.size(), [&](std::size_t i) {
    rows[i] = tet_rows(*list.volumes[prims[i].item].mesh, prims[i].index);
  });
  for (std::size_t s = 0; s < list.surfaces.size(); ++s) {
    const TriMesh3& mesh = *list.surfaces[s].mesh;
    for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
      glm::dvec3 p[3];
      for (int i = 0; i < 3; ++i) p[i] = world_point(mesh, mesh.triangles[k][i]);
      Prim pr{1, std::uint32_t(s), std::uint32_t(k), 0, 0, -1, -1};
      if (pixel_bounds(vp, cam, p, 3, pr.x0, pr.y0, pr.x1, pr.y1)) prims.push_back(pr);
    }
  }
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
  std::vector<std::vector<std::uint32_t>> bins(std::size_t(tiles_x) * tiles_y);
  for (std::size_t i = 0; i < prims.size(); ++i) {
    const Prim& pr = prims[i];
    for (int ty = pr.y0 / kTile; ty <= pr.y1 / kTile; ++ty)
      for (int tx = pr.x0 / kTile; tx <= pr.x1 / kTile; ++tx)
        bins[std::size_t(ty) * tiles_x + tx].push_back(std::uint32_t(i));
  }

  ImageF image(W, H);
  tbb::parallel_for(std::size_t(0), bins.size(), [&](std::size_t b) {
    const int tx = int(b % tiles_x), ty = int(b / tiles_x);
    const int px0 = tx * kTile, py0 = ty * kTile;
    const int px1 = std::min(W, px0 + kTile), py1 = std::min(H, py0 + kTile);
    double acc[kTile][kTile][4] = {};
    Ray rays[kTile][kTile];
    PixelLine lines[kTile][kTile];
    for (int y = py0; y < py1; ++y)
      for (int x = px0; x < px1; ++x) {
        rays[y - py0][x - px0] = pixel_ray(cam, inv, x, y);
        lines[y - py0][x - px0] = pixel_line(rays[y - py0][x - px0], screen_right, screen_up);
      }
    for (std::uint32_t pi : bins[b]) {
      const Prim& pr = prims[pi];
      const int xa = std::max(pr.x0, px0), xb = std::min(pr.x1, px1 - 1);
      const int ya = std::max(pr.y0, py0), yb = std::min(pr.y1, py1 - 1);
      for (int y = ya; y <= yb; ++y)
        for (int x = xa; x <= xb; ++x) {
          const Ray& ray = rays[y - py0][x - px0];
          const PixelLine& line = lines[y - py0][x - px0];
          double contrib[4];
          if (pr.kind == 0) {
            const TetRows& r = rows[pi];
            if (r.flat) continue;  // no ray has length inside a flat tetrahedron
            const ThickTetMesh& mesh = *list.volumes[pr.item].mesh;
            CgalPoint corners[4];
            for (int i = 0; i < 4; ++i)
              corners[i] = cgal_point(world_point(mesh, mesh.tets[pr.index][i]));
            if (!crosses_tet(line, corners)) continue;  // the exact decision, with the tie rule
            double a[4], bb[4], s0 = -std::numeric_limits<double>::infinity(),
                              s1 = std::numeric_limits<double>::infinity();
            for (int i = 0; i < 4; ++i) {
              a[i] = r.row[i][0] * ray.origin.x + r.row[i][1] * ray.origin.y +
                     r.row[i][2] * ray.origin.z + r.row[i][3];
              bb[i] = r.row[i][0] * ray.direction.x + r.row[i][1] * ray.direction.y +
                      r.row[i][2] * ray.direction.z;
              // A face parallel to the ray (bb = 0) does not bound the segment: the exact test
              // above already put the ray on its inner side.
              if (bb[i] > 0) s0 = std::max(s0, -a[i] / bb[i]);
              else if (bb[i] < 0) s1 = std::min(s1, -a[i] / bb[i]);
            }
            if (std::isinf(s0) || std::isinf(s1)) continue;
            if (!(s1 > s0)) s1 = s0;  // a crossing of rounding-error length
            double t0 = 0, t1 = 0, d0 = 0, d1 = 0;
            for (int i = 0; i < 4; ++i) {
              const double l0 = a[i] + s0 * bb[i], l1 = a[i] + s1 * bb[i];
              t0 += l0 * r.t[i], t1 += l1 * r.t[i];
              d0 += l0 * r.dt[i], d1 += l1 * r.dt[i];
            }
            if (ignore_dt) d0 = d1 = 1.0;
            const VolumeItem& item = list.volumes[pr.item];
            integrate_segment(item.colours, item.tau, s1 - s0, t0, t1, d0, d1, contrib);
          } else {
            const SurfaceItem& item = list.surfaces[pr.item];
            const auto& tri = item.mesh->triangles[pr.index];
            glm::dvec3 p[3];
            for (int i = 0; i < 3; ++i) p[i] = world_point(*item.mesh, tri[i]);
            // Does the ray cross the triangle? Exactly, with the same tie rule as tetrahedra (a
            // ray through an edge shared by two triangles of a surface crosses one of them).
            CgalPoint c[3];
            for (int i = 0; i < 3; ++i) c[i] = cgal_point(p[i]);
            if (!crosses_triangle(line_side(line, c[0], c[1]), line_side(line, c[1], c[2]),
                                  line_side(line, c[2], c[0])))
              continue;
            const glm::dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
            const glm::dvec3 nrm = glm::cross(e1, e2);
            const double shade = 0.3 + 0.7 * std::abs(glm::dot(nrm / glm::length(nrm), fwd));
            const double w = shade * item.opacity_depth;
            for (int c = 0; c < 3; ++c) contrib[c] = w * item.colour[c];
            contrib[3] = w;
          }
          double* dst = acc[y - py0][x - px0];
          for (int c = 0; c < 4; ++c)
            dst[c] = maximum ? std::max(dst[c], contrib[c]) : dst[c] + contrib[c];
        }
    }
    for (int y = py0; y < py1; ++y)
      for (int x = px0; x < px1; ++x)
        for (int c = 0; c < 4; ++c) image.pixel(x, y)[c] = float(acc[y - py0][x - px0][c]);
  });
  return image;
}

}  // namespace tviv::render
