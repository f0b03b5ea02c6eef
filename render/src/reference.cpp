#include "tviv/render/reference.hpp"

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

TetRows tet_rows(const ThickTetMesh& mesh, std::size_t k) {
  TetRows r;
  const auto& tet = mesh.tets[k];
  glm::dvec3 v[4];
  for (int i = 0; i < 4; ++i) {
    const auto& q = mesh.points[tet[i]];
    v[i] = glm::dvec3(q[0], q[1], q[2]);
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

  // Precompute per-primitive data and pixel bounds; bin into tiles in a fixed order.
  std::vector<std::vector<TetRows>> rows(list.volumes.size());
  std::vector<Prim> prims;
  for (std::size_t v = 0; v < list.volumes.size(); ++v) {
    const ThickTetMesh& mesh = *list.volumes[v].mesh;
    if (mesh.t.size() != mesh.points.size() || mesh.dt.size() != mesh.points.size())
      throw std::invalid_argument("ThickTetMesh: t and dt need one value per point");
    rows[v].resize(mesh.tets.size());
    std::vector<Prim> local(mesh.tets.size());
    tbb::parallel_for(std::size_t(0), mesh.tets.size(), [&](std::size_t k) {
      rows[v][k] = tet_rows(mesh, k);
      glm::dvec3 p[4];
      for (int i = 0; i < 4; ++i) {
        const auto& q = mesh.points[mesh.tets[k][i]];
        p[i] = glm::dvec3(q[0], q[1], q[2]);
      }
      Prim pr{0, std::uint32_t(v), std::uint32_t(k), 0, 0, -1, -1};
      if (!rows[v][k].flat && !pixel_bounds(vp, cam, p, 4, pr.x0, pr.y0, pr.x1, pr.y1))
        pr.x1 = -1;
      if (rows[v][k].flat) pr.x1 = -1;
      local[k] = pr;
    });
    for (const Prim& pr : local)
      if (pr.x1 >= pr.x0) prims.push_back(pr);
  }
  for (std::size_t s = 0; s < list.surfaces.size(); ++s) {
    const TriMesh3& mesh = *list.surfaces[s].mesh;
    for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
      glm::dvec3 p[3];
      for (int i = 0; i < 3; ++i) {
        const auto& q = mesh.points[mesh.triangles[k][i]];
        p[i] = glm::dvec3(q[0], q[1], q[2]);
      }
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
    for (int y = py0; y < py1; ++y)
      for (int x = px0; x < px1; ++x) rays[y - py0][x - px0] = pixel_ray(cam, inv, x, y);
    for (std::uint32_t pi : bins[b]) {
      const Prim& pr = prims[pi];
      const int xa = std::max(pr.x0, px0), xb = std::min(pr.x1, px1 - 1);
      const int ya = std::max(pr.y0, py0), yb = std::min(pr.y1, py1 - 1);
      for (int y = ya; y <= yb; ++y)
        for (int x = xa; x <= xb; ++x) {
          const Ray& ray = rays[y - py0][x - px0];
          double contrib[4];
          if (pr.kind == 0) {
            const TetRows& r = rows[pr.item][pr.index];
            double a[4], bb[4], s0 = -std::numeric_limits<double>::infinity(),
                              s1 = std::numeric_limits<double>::infinity();
            bool miss = false;
            for (int i = 0; i < 4; ++i) {
              a[i] = r.row[i][0] * ray.origin.x + r.row[i][1] * ray.origin.y +
                     r.row[i][2] * ray.origin.z + r.row[i][3];
              bb[i] = r.row[i][0] * ray.direction.x + r.row[i][1] * ray.direction.y +
                      r.row[i][2] * ray.direction.z;
              if (bb[i] > 0) s0 = std::max(s0, -a[i] / bb[i]);
              else if (bb[i] < 0) s1 = std::min(s1, -a[i] / bb[i]);
              else if (a[i] < 0) miss = true;
            }
            if (miss || !(s1 > s0) || std::isinf(s0) || std::isinf(s1)) continue;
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
            for (int i = 0; i < 3; ++i) {
              const auto& q = item.mesh->points[tri[i]];
              p[i] = glm::dvec3(q[0], q[1], q[2]);
            }
            // Moller-Trumbore: does the ray cross the triangle?
            const glm::dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
            const glm::dvec3 h = glm::cross(ray.direction, e2);
            const double det = glm::dot(e1, h);
            if (det == 0.0) continue;
            const glm::dvec3 sv = ray.origin - p[0];
            const double u = glm::dot(sv, h) / det;
            if (u < 0 || u > 1) continue;
            const glm::dvec3 q = glm::cross(sv, e1);
            const double v = glm::dot(ray.direction, q) / det;
            if (v < 0 || u + v > 1) continue;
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
