#include "gl/cpu_classification.hpp"

#include <algorithm>
#include <cstring>

namespace tviv::render::gl {

namespace {

double orient2(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

void put(PtVertex& v, const glm::dvec3& p, double dz, double tf, double tb, double dtf, double dtb,
         double dt_min, double dt_max, std::uint32_t tet) {
  v = PtVertex{float(p.x), float(p.y), float(p.z), float(dz), float(tf), float(tb),
               float(dtf), float(dtb), float(dt_min), float(dt_max), tet};
}

}  // namespace

int classify_tet(const ThickTetMesh& mesh, std::size_t tet_index, const glm::dvec3& shift,
                 const glm::dmat4& vp, std::uint32_t local, std::uint32_t global, PtVertex* verts,
                 std::uint32_t* idx) {
  const auto& tet = mesh.tets[tet_index];
  glm::dvec3 p[4];
  glm::dvec2 s[4];
  double w[4], t[4], dt[4];
  for (int i = 0; i < 4; ++i) {
    p[i] = relative_to(mesh.points[tet[i]], shift);
    const glm::dvec4 c = vp * glm::dvec4(p[i], 1.0);
    w[i] = c.w;
    s[i] = glm::dvec2(c.x, c.y) / c.w;
    t[i] = mesh.t[tet[i]];
    dt[i] = mesh.dt[tet[i]];
  }
  const std::uint32_t base = global * kVerticesPerTet;
  auto degenerate_from = [&](int first_triangle) {
    for (int k = first_triangle * 3; k < kIndicesPerTet; ++k) idx[k] = base;
  };
  bool behind = false;
  for (double wi : w) behind |= !(wi > 0.0);
  if (behind) {  // a vertex behind the eye: not drawn (cameras from fit_camera never do this)
    std::memset(verts, 0, sizeof(PtVertex) * kVerticesPerTet);
    degenerate_from(0);
    return 0;
  }
  const double dt_min = std::min({dt[0], dt[1], dt[2], dt[3]});
  const double dt_max = std::max({dt[0], dt[1], dt[2], dt[3]});
  for (int i = 0; i < 4; ++i)
    put(verts[i + 1], p[i], 0.0, t[i], t[i], dt[i], dt[i], dt_min, dt_max, local);

  // The affine dependence of the four screen points, sum mu_i (s_i, 1) = 0, from one set of four
  // orientation determinants: its sign pattern is the Shirley-Tuchman class, and because every
  // decision reads the same four numbers the decisions are consistent with each other.
  const double mu[4] = {orient2(s[1], s[2], s[3]), -orient2(s[0], s[2], s[3]),
                        orient2(s[0], s[1], s[3]), -orient2(s[0], s[1], s[2])};
  int n_pos = 0, n_neg = 0;
  for (double m : mu) n_pos += m > 0, n_neg += m < 0;
  if (n_pos == 1 || n_neg == 1) {
    // One vertex i inside (or on) the triangle of the other three: 3 triangles around it.
    const double sign = n_pos == 1 ? 1.0 : -1.0;
    int i = 0;
    while (!(sign * mu[i] > 0)) ++i;
    const int j = (i + 1) % 4, k = (i + 2) % 4, l = (i + 3) % 4;
    // Screen barycentrics of s_i in (s_j, s_k, s_l) are -mu_j / mu_i; world barycentrics on the
    // face divide by w (perspective-correct).
    double lj = std::max(0.0, -sign * mu[j]) / w[j], lk = std::max(0.0, -sign * mu[k]) / w[k],
           ll = std::max(0.0, -sign * mu[l]) / w[l];
    const double sum = lj + lk + ll;
    lj /= sum, lk /= sum, ll /= sum;
    const glm::dvec3 back = lj * p[j] + lk * p[k] + ll * p[l];
    put(verts[0], p[i], glm::length(back - p[i]), t[i], lj * t[j] + lk * t[k] + ll * t[l], dt[i],
        lj * dt[j] + lk * dt[k] + ll * dt[l], dt_min, dt_max, local);
    const std::uint32_t T = base, J = base + 1 + j, K = base + 1 + k, L = base + 1 + l;
    const std::uint32_t tri[9] = {T, J, K, T, K, L, T, L, J};
    std::copy(tri, tri + 9, idx);
    degenerate_from(3);
    return 3;
  }
  if (n_pos == 2 && n_neg == 2) {
    // The diagonals (a, b) (positive) and (c, d) (negative) of the quadrilateral silhouette
    // cross at (mu_a s_a + mu_b s_b) / (mu_a + mu_b): 4 triangles around the crossing.
    int a = -1, b = -1, c = -1, d = -1;
    for (int q = 0; q < 4; ++q) {
      if (mu[q] > 0) (a < 0 ? a : b) = q;
      else (c < 0 ? c : d) = q;
    }
    const double sig = mu[b] / (mu[a] + mu[b]), nu = mu[d] / (mu[c] + mu[d]);  // screen params
    const double u = sig * w[a] / ((1 - sig) * w[b] + sig * w[a]);
    const double v = nu * w[c] / ((1 - nu) * w[d] + nu * w[c]);
    const glm::dvec3 P = (1 - u) * p[a] + u * p[b], Q = (1 - v) * p[c] + v * p[d];
    put(verts[0], P, glm::length(P - Q), (1 - u) * t[a] + u * t[b], (1 - v) * t[c] + v * t[d],
        (1 - u) * dt[a] + u * dt[b], (1 - v) * dt[c] + v * dt[d], dt_min, dt_max, local);
    const std::uint32_t T = base, A = base + 1 + a, B = base + 1 + b, C = base + 1 + c,
                        D = base + 1 + d;
    const std::uint32_t tri[12] = {T, A, C, T, C, B, T, B, D, T, D, A};
    std::copy(tri, tri + 12, idx);
    return 4;
  }
  // Screen projection of zero area: nothing to draw.
  verts[0] = verts[1];
  degenerate_from(0);
  return 0;
}

int cover_tet(const CoverInput& in, double dt_scale, double split_area, CoverVertex* out) {
  glm::dvec2 s[4];
  for (int k = 0; k < 4; ++k) s[k] = glm::dvec2(in.ndc[k]);
  const double mu[4] = {orient2(s[1], s[2], s[3]), -orient2(s[0], s[2], s[3]),
                        orient2(s[0], s[1], s[3]), -orient2(s[0], s[1], s[2])};
  int n_pos = 0, n_neg = 0;
  for (double m : mu) n_pos += m > 0, n_neg += m < 0;
  const bool triangle = n_pos == 1 || n_neg == 1, quad = n_pos == 2 && n_neg == 2;
  if (!triangle && !quad) return 0;  // zero area on the screen
  // Ray parameter: NDC depth relative to vertex 0, affine along every (parallel) ray. At a fixed
  // screen point the barycentric coordinates change along the ray in proportion to mu:
  // d lambda_i / dz = mu_i / sum_k mu_k (z_k - z_0) = b_i (see pt_classify.geom.glsl).
  double z4[4], depth = 0;
  for (int k = 0; k < 4; ++k) {
    z4[k] = in.ndc[k].z - in.ndc[0].z;
    depth += mu[k] * z4[k];
  }
  if (depth == 0.0) return 0;  // flat: no ray has length inside it
  double inv_b[4];
  int n_entry = 0, n_exit = 0;
  float rate[4], t[4], dt[4];
  for (int k = 0; k < 4; ++k) {
    const double b = mu[k] / depth;
    inv_b[k] = b != 0.0 ? depth / mu[k] : 0.0;
    n_entry += b > 0.0, n_exit += b < 0.0;
    rate[k] = float(b);
    t[k] = float(in.t[k]);
    dt[k] = float(dt_scale * in.dt[k]);
  }
  if (n_entry == 0 || n_exit == 0) return 0;
  // At vertex k the ray passes the vertex at parameter z4[k], in the planes of the three faces
  // through it; face k's plane (lambda_k = 1 + b_k (s - z4[k]) = 0) is at z4[k] - 1 / b_k.
  struct Values { double x, y, z, face[4]; };
  auto at_vertex = [&](int k) {
    Values v{in.ndc[k].x, in.ndc[k].y, in.ndc[k].z, {z4[k], z4[k], z4[k], z4[k]}};
    v.face[k] -= inv_b[k];
    return v;
  };
  int n = 0;
  auto put = [&](const Values& v) {
    CoverVertex& c = out[n++];
    c.ndc[0] = float(v.x), c.ndc[1] = float(v.y), c.ndc[2] = float(v.z);
    for (int f = 0; f < 4; ++f) {
      c.face[f] = float(v.face[f]);
      c.rate[f] = rate[f], c.t[f] = t[f], c.dt[f] = dt[f];
    }
  };
  if (triangle) {
    const double sign = n_pos == 1 ? 1.0 : -1.0;
    int i = 0;
    while (!(sign * mu[i] > 0)) ++i;
    for (int q = 1; q <= 3; ++q) put(at_vertex((i + q) & 3));
    return n;
  }
  int a = -1, bb = -1, c = -1, d = -1;
  for (int q = 0; q < 4; ++q) {
    if (mu[q] > 0) (a < 0 ? a : bb) = q;
    else (c < 0 ? c : d) = q;
  }
  // One triangle around the quadrilateral, as the geometry shader draws it: apex P at an end of
  // one diagonal, its other corners on the rays from P through the other diagonal's ends, scaled
  // by k so that their edge passes through the fourth vertex. It has k - 1 times the
  // quadrilateral's area (sum |mu| / 4) outside it.
  const double ra = std::abs(mu[a]), rb = std::abs(mu[bb]), rc = std::abs(mu[c]), rd = std::abs(mu[d]);
  const double r1 = std::min(ra, rb) / std::max(ra, rb), r2 = std::min(rc, rd) / std::max(rc, rd);
  const double extra_area = std::min(r1, r2) * (ra + rb + rc + rd) / 4;
  if (extra_area > split_area) {
    // Two triangles along the diagonal a b of the quadrilateral a c b d: a c b and b d a.
    const Values va = at_vertex(a), vb = at_vertex(bb);
    put(va), put(at_vertex(c)), put(vb);
    put(vb), put(at_vertex(d)), put(va);
    return n;
  }
  int P, X, Y;
  double k;
  if (r1 <= r2) P = ra <= rb ? a : bb, X = c, Y = d, k = 1.0 + r1;
  else P = rc <= rd ? c : d, X = a, Y = bb, k = 1.0 + r2;
  const Values vp = at_vertex(P);
  auto extrapolate = [&](const Values& x) {
    Values v = vp;
    v.x += k * (x.x - vp.x), v.y += k * (x.y - vp.y);  // z stays P's (inside the clip volume)
    for (int f = 0; f < 4; ++f) v.face[f] += k * (x.face[f] - vp.face[f]);
    return v;
  };
  put(vp), put(extrapolate(at_vertex(X))), put(extrapolate(at_vertex(Y)));
  return n;
}

void ray_tet(const ThickTetMesh& mesh, std::size_t tet_index, const glm::dvec3& shift,
             RayTet& out) {
  const auto& tet = mesh.tets[tet_index];
  glm::dvec3 v[4];
  for (int i = 0; i < 4; ++i) {
    v[i] = relative_to(mesh.points[tet[i]], shift);
    out.t[i] = float(mesh.t[tet[i]]);
    out.dt[i] = float(mesh.dt[tet[i]]);
  }
  const glm::dmat3 m(v[1] - v[0], v[2] - v[0], v[3] - v[0]);
  const double det = glm::determinant(m);
  if (det == 0.0) {  // flat tetrahedron: no ray has length inside it; make every ray miss
    for (auto& r : out.row) r[0] = r[1] = r[2] = 0, r[3] = -1;
    return;
  }
  const glm::dmat3 inv = glm::inverse(m);  // inv * (p - v0) = (l1, l2, l3)
  double sum_row[3] = {0, 0, 0}, sum_w = 0;
  for (int i = 1; i < 4; ++i) {
    const glm::dvec3 row(inv[0][i - 1], inv[1][i - 1], inv[2][i - 1]);
    const double wv = -glm::dot(row, v[0]);
    out.row[i][0] = float(row.x), out.row[i][1] = float(row.y), out.row[i][2] = float(row.z);
    out.row[i][3] = float(wv);
    sum_row[0] += row.x, sum_row[1] += row.y, sum_row[2] += row.z, sum_w += wv;
  }
  out.row[0][0] = float(-sum_row[0]), out.row[0][1] = float(-sum_row[1]);
  out.row[0][2] = float(-sum_row[2]), out.row[0][3] = float(1.0 - sum_w);
}

}  // namespace tviv::render::gl
