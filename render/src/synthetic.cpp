#include "tviv/render/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

namespace tviv::render::synthetic {
namespace {

using P3 = std::array<double, 3>;

double det3(const P3& a, const P3& b, const P3& c) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
}
P3 sub(const P3& a, const P3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double orient3(const P3& a, const P3& b, const P3& c, const P3& d) {
  return det3(sub(b, a), sub(c, a), sub(d, a));
}
bool zero_area(const P3& a, const P3& b, const P3& c) {
  const P3 u = sub(b, a), v = sub(c, a);
  return u[1] * v[2] - u[2] * v[1] == 0 && u[2] * v[0] - u[0] * v[2] == 0 &&
         u[0] * v[1] - u[1] * v[0] == 0;
}

}  // namespace

ThickTetMesh project_along_t(const SimplexMesh4& in) {
  ThickTetMesh out;
  out.origin = in.origin;
  for (std::size_t s = 0; s < in.simplices.size(); ++s) {
    P3 p[5];
    double t[5];
    for (int i = 0; i < 5; ++i) {
      const auto& q = in.points[in.simplices[s][i]];
      p[i] = {q[0], q[1], q[2]};
      t[i] = q[3];
    }
    // Affine dependence: lambda_i = (-1)^i det(Q without Q_i), Q_i = (P_i, 1); computed as the
    // orientation of the other four points.
    double lambda[5];
    for (int i = 0; i < 5; ++i) {
      int o[4], k = 0;
      for (int j = 0; j < 5; ++j)
        if (j != i) o[k++] = j;
      lambda[i] = ((i % 2) ? -1.0 : 1.0) * orient3(p[o[0]], p[o[1]], p[o[2]], p[o[3]]);
    }
    double big = 0, sum_pos = 0, t_pos = 0, t_neg = 0, p_pos[3] = {0, 0, 0};
    for (double l : lambda) big = std::max(big, std::abs(l));
    if (big == 0) continue;  // all five coplanar: no volume
    bool pos[5], neg[5];
    for (int i = 0; i < 5; ++i) {
      pos[i] = lambda[i] > 0;
      neg[i] = lambda[i] < 0;
      if (pos[i]) {
        sum_pos += lambda[i];
        t_pos += lambda[i] * t[i];
        for (int c = 0; c < 3; ++c) p_pos[c] += lambda[i] * p[i][c];
      } else if (neg[i]) {
        t_neg -= lambda[i] * t[i];
      }
    }
    const P3 R = {p_pos[0] / sum_pos, p_pos[1] / sum_pos, p_pos[2] / sum_pos};
    const double tp = t_pos / sum_pos, tn = t_neg / sum_pos;
    const std::uint32_t base = std::uint32_t(out.points.size());
    for (int i = 0; i < 5; ++i) {
      out.points.push_back(p[i]);
      out.t.push_back(t[i]);
      out.dt.push_back(0.0);
    }
    out.points.push_back(R);
    out.t.push_back(0.5 * (tp + tn));
    out.dt.push_back(std::abs(tp - tn));
    int n_pos = 0, n_neg = 0;
    for (int i = 0; i < 5; ++i) n_pos += pos[i], n_neg += neg[i];
    const std::uint8_t cls = std::uint8_t(n_pos * 10 + n_neg);
    // Boundary triangles of the hull not containing R (a triangle contains R iff it contains
    // all positive or all negative points).
    for (int i = 0; i < 5; ++i)
      for (int j = i + 1; j < 5; ++j)
        for (int k = j + 1; k < 5; ++k) {
          if (zero_area(p[i], p[j], p[k])) continue;
          bool has_all_pos = true, has_all_neg = true;
          for (int m = 0; m < 5; ++m) {
            const bool in_tri = m == i || m == j || m == k;
            if (pos[m] && !in_tri) has_all_pos = false;
            if (neg[m] && !in_tri) has_all_neg = false;
          }
          if (has_all_pos || has_all_neg) continue;
          int above = 0, below = 0;
          for (int m = 0; m < 5; ++m) {
            if (m == i || m == j || m == k) continue;
            const double o = orient3(p[i], p[j], p[k], p[m]);
            above += o > 0, below += o < 0;
          }
          if (above && below) continue;  // not on the hull
          out.tets.push_back({base + 5, base + std::uint32_t(i), base + std::uint32_t(j),
                              base + std::uint32_t(k)});
          out.tet_class.push_back(cls);
          out.tet_source.push_back(std::uint32_t(s));
        }
  }
  return out;
}

TetMesh3 grid_tets(int nx, int ny, int nz, std::array<double, 3> origin,
                   const std::function<bool(int, int, int)>& keep) {
  TetMesh3 mesh;
  auto node = [&](int i, int j, int k) {
    return std::uint32_t((std::size_t(k) * (ny + 1) + j) * (nx + 1) + i);
  };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        mesh.points.push_back({origin[0] + i, origin[1] + j, origin[2] + k});
        mesh.t.push_back(0.0);
        mesh.f.push_back(0.0);
      }
  static constexpr int kPerm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                      {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (keep && !keep(i, j, k)) continue;
        for (const auto& perm : kPerm) {
          int c[3] = {i, j, k};
          std::array<std::uint32_t, 4> tet;
          tet[0] = node(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[perm[s]];
            tet[s + 1] = node(c[0], c[1], c[2]);
          }
          mesh.tets.push_back(tet);
        }
      }
  return mesh;
}

SimplexMesh4 swept_cubes(int nx, int ny, int nz, std::array<double, 3> velocity, double t0,
                         double t1, std::array<double, 3> origin,
                         const std::function<bool(int, int, int)>& keep) {
  SimplexMesh4 out;
  // Generic interior point of each cell: dyadic fractions along the four edge directions.
  static constexpr double kApex[4] = {0.40625, 0.34375, 0.59375, 0.46875};
  static constexpr int kPerm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                      {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const double dt = t1 - t0;
  const std::array<double, 4> edge_t = {velocity[0] * dt, velocity[1] * dt, velocity[2] * dt, dt};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (keep && !keep(i, j, k)) continue;
        const std::array<double, 4> o = {origin[0] + i, origin[1] + j, origin[2] + k, t0};
        auto corner = [&](const int b[4]) {
          std::array<double, 4> p = o;
          for (int d = 0; d < 3; ++d) p[d] += b[d];
          for (int c = 0; c < 4; ++c) p[c] += b[3] * edge_t[c];
          return p;
        };
        const std::uint32_t first = std::uint32_t(out.points.size());
        for (int bits = 0; bits < 16; ++bits) {
          const int b[4] = {bits & 1, (bits >> 1) & 1, (bits >> 2) & 1, (bits >> 3) & 1};
          out.points.push_back(corner(b));
        }
        const int apex_b[4] = {0, 0, 0, 0};
        std::array<double, 4> apex = corner(apex_b);
        for (int d = 0; d < 3; ++d) apex[d] += kApex[d];
        for (int c = 0; c < 4; ++c) apex[c] += kApex[3] * edge_t[c];
        const std::uint32_t A = std::uint32_t(out.points.size());
        out.points.push_back(apex);
        for (int axis = 0; axis < 4; ++axis)
          for (int side = 0; side < 2; ++side) {
            int free_axes[3], n = 0;
            for (int d = 0; d < 4; ++d)
              if (d != axis) free_axes[n++] = d;
            for (const auto& perm : kPerm) {
              int b[4] = {0, 0, 0, 0};
              b[axis] = side;
              std::array<std::uint32_t, 5> s;
              s[0] = A;
              auto index = [&] { return first + std::uint32_t(b[0] | b[1] << 1 | b[2] << 2 | b[3] << 3); };
              s[1] = index();
              for (int step = 0; step < 3; ++step) {
                b[free_axes[perm[step]]] = 1;
                s[2 + step] = index();
              }
              out.simplices.push_back(s);
            }
          }
      }
  out.keys.resize(out.points.size());
  out.values.assign(out.points.size(), 0.0);
  out.simplex_cell.assign(out.simplices.size(), 0);
  return out;
}

ThickTetMesh random_thick_tets(std::size_t n, std::uint64_t seed, double size, double t0,
                               double t1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ThickTetMesh mesh;
  for (std::size_t k = 0; k < n; ++k) {
    const P3 c = {size / 2 + unit(rng) * (1 - size), size / 2 + unit(rng) * (1 - size),
                  size / 2 + unit(rng) * (1 - size)};
    const std::uint32_t first = std::uint32_t(mesh.points.size());
    for (int i = 0; i < 4; ++i) {
      mesh.points.push_back({c[0] + (unit(rng) - 0.5) * size, c[1] + (unit(rng) - 0.5) * size,
                             c[2] + (unit(rng) - 0.5) * size});
      mesh.t.push_back(t0 + unit(rng) * (t1 - t0));
      mesh.dt.push_back(unit(rng));
    }
    mesh.tets.push_back({first, first + 1, first + 2, first + 3});
    mesh.tet_class.push_back(0);
    mesh.tet_source.push_back(std::uint32_t(k));
  }
  return mesh;
}

TriMesh3 boundary_triangles(const TetMesh3& mesh) {
  std::map<std::array<std::uint32_t, 3>, std::pair<int, std::array<std::uint32_t, 3>>> faces;
  for (const auto& tet : mesh.tets)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<std::uint32_t, 3> f;
      int k = 0;
      for (int i = 0; i < 4; ++i)
        if (i != skip) f[k++] = tet[i];
      auto key = f;
      std::sort(key.begin(), key.end());
      auto& e = faces[key];
      ++e.first;
      e.second = f;
    }
  TriMesh3 out;
  out.origin = mesh.origin;
  out.points = mesh.points;
  out.t = mesh.t.size() == mesh.points.size() ? mesh.t : std::vector<double>(mesh.points.size());
  for (const auto& [key, e] : faces)
    if (e.first == 1) out.triangles.push_back(e.second);
  return out;
}

}  // namespace tviv::render::synthetic
