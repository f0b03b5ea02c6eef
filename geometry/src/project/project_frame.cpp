// Projection frames and class tables.
#include <cmath>
#include <string>

#include "tviv/core/error.hpp"
#include "tviv/geometry/project.hpp"

namespace tviv {

std::string_view projection_class_name(ProjectionClass c) {
  switch (c) {
    case ProjectionClass::flat: return "flat";
    case ProjectionClass::c1: return "1";
    case ProjectionClass::c2: return "2";
    case ProjectionClass::c3a: return "3a";
    case ProjectionClass::c3b: return "3b";
    case ProjectionClass::c4: return "4";
    case ProjectionClass::c5: return "5";
  }
  return "?";
}

int table2_tet_count(ProjectionClass c) {
  static constexpr int counts[kProjectionClassCount] = {0, 6, 4, 4, 3, 2, 1};
  return counts[static_cast<int>(c)];
}

int table1_tet_count(ProjectionClass c) {
  static constexpr int counts[kProjectionClassCount] = {0, 2, 1, 2, 1, 1, 1};
  return counts[static_cast<int>(c)];
}

ProjectionClass projection_class_from_signs(const std::array<std::int8_t, 5>& sign) {
  int pos = 0, neg = 0;
  for (auto s : sign) {
    pos += s > 0;
    neg += s < 0;
  }
  const int lo = pos < neg ? pos : neg, hi = pos < neg ? neg : pos;
  const int zeros = 5 - pos - neg;
  if (lo == 0) return ProjectionClass::flat;  // all zero (an affine dependence has both signs)
  switch (zeros) {
    case 0: return lo == 2 ? ProjectionClass::c1 : ProjectionClass::c2;
    case 1: return lo == 2 ? ProjectionClass::c3a : ProjectionClass::c3b;
    case 2: return ProjectionClass::c4;
    default: return hi == 1 ? ProjectionClass::c5 : ProjectionClass::flat;
  }
}

std::array<double, 3> ProjectionFrame::project(const std::array<double, 4>& p) const {
  if (axis == 3 && direction[3] > 0) return {p[0], p[1], p[2]};
  std::array<double, 3> u{};
  for (int j = 0; j < 3; ++j)
    u[j] = basis[j][0] * p[0] + basis[j][1] * p[1] + basis[j][2] * p[2] + basis[j][3] * p[3];
  return u;
}

double ProjectionFrame::along(const std::array<double, 4>& p) const {
  if (axis >= 0) return direction[axis] > 0 ? p[axis] : -p[axis];
  return direction[0] * p[0] + direction[1] * p[1] + direction[2] * p[2] + direction[3] * p[3];
}

namespace {
double det4(const std::array<std::array<double, 4>, 4>& m) {
  // Laplace expansion; only its sign is used (it is +-1 up to rounding for an orthonormal frame).
  double d = 0;
  for (int c = 0; c < 4; ++c) {
    double minor[3][3];
    for (int r = 1; r < 4; ++r)
      for (int k = 0, kk = 0; k < 4; ++k)
        if (k != c) minor[r - 1][kk++] = m[r][k];
    const double m3 = minor[0][0] * (minor[1][1] * minor[2][2] - minor[1][2] * minor[2][1]) -
                      minor[0][1] * (minor[1][0] * minor[2][2] - minor[1][2] * minor[2][0]) +
                      minor[0][2] * (minor[1][0] * minor[2][1] - minor[1][1] * minor[2][0]);
    d += (c % 2 ? -1.0 : 1.0) * m[0][c] * m3;
  }
  return d;
}
}  // namespace

ProjectionFrame make_projection_frame(const std::array<double, 4>& direction) {
  double norm2 = 0;
  for (double c : direction) {
    if (!std::isfinite(c))
      throw InputError("", "--direction", "projection direction has a NaN or infinite component");
    norm2 += c * c;
  }
  if (!(norm2 > 0) || !std::isfinite(norm2))
    throw InputError("", "--direction", "projection direction must be a nonzero finite vector");
  ProjectionFrame f;
  int nonzero = 0, axis = -1;
  for (int k = 0; k < 4; ++k)
    if (direction[k] != 0) ++nonzero, axis = k;
  if (nonzero == 1) {  // an axis: the other axes, exactly
    f.axis = axis;
    f.direction = {0, 0, 0, 0};
    f.direction[axis] = direction[axis] > 0 ? 1.0 : -1.0;
    int j = 0;
    for (int k = 0; k < 4; ++k) {
      if (k == axis) continue;
      f.basis[j] = {0, 0, 0, 0};
      f.basis[j][k] = 1.0;
      ++j;
    }
  } else {
    const double norm = std::sqrt(norm2);
    f.axis = -1;
    for (int k = 0; k < 4; ++k) f.direction[k] = direction[k] / norm;
    // Householder reflection H = I - 2 v v^T / (v.v) with H e_m = -sign(d_m) d: its other
    // columns are an orthonormal basis of d's complement.
    int m = 0;
    for (int k = 1; k < 4; ++k)
      if (std::abs(f.direction[k]) > std::abs(f.direction[m])) m = k;
    std::array<double, 4> v = f.direction;
    v[m] += f.direction[m] > 0 ? 1.0 : -1.0;
    double vv = 0;
    for (double c : v) vv += c * c;
    int j = 0;
    for (int k = 0; k < 4; ++k) {
      if (k == m) continue;
      for (int r = 0; r < 4; ++r) f.basis[j][r] = (r == k ? 1.0 : 0.0) - 2.0 * v[r] * v[k] / vv;
      ++j;
    }
  }
  const std::array<std::array<double, 4>, 4> m{f.basis[0], f.basis[1], f.basis[2], f.direction};
  if (det4(m) < 0)
    for (double& c : f.basis[2]) c = -c;
  return f;
}

}  // namespace tviv
