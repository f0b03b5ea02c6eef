#pragma once
// Private helpers of the table validators: exact integer determinants and ranks, oriented faces.
#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tviv/geometry/table_generation.hpp"

namespace tviv::validate::detail {

using Matrix = std::vector<std::vector<long long>>;

// Exact determinant of a square integer matrix (Bareiss fraction-free elimination; every
// intermediate is a minor of the input, so small inputs stay small).
inline long long det_exact(Matrix m) {
  const int n = static_cast<int>(m.size());
  if (n == 0) return 1;
  long long sign = 1;
  __int128 prev = 1;
  std::vector<std::vector<__int128>> a(n, std::vector<__int128>(n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a[i][j] = m[i][j];
  for (int k = 0; k < n - 1; ++k) {
    if (a[k][k] == 0) {
      int r = k + 1;
      while (r < n && a[r][k] == 0) ++r;
      if (r == n) return 0;
      std::swap(a[k], a[r]);
      sign = -sign;
    }
    for (int i = k + 1; i < n; ++i)
      for (int j = k + 1; j < n; ++j) a[i][j] = (a[i][j] * a[k][k] - a[i][k] * a[k][j]) / prev;
    prev = a[k][k];
  }
  return sign * static_cast<long long>(a[n - 1][n - 1]);
}

// Exact rank of an integer matrix (rows), by fraction-free elimination.
inline int rank_exact(Matrix m) {
  const int rows = static_cast<int>(m.size());
  if (rows == 0) return 0;
  const int cols = static_cast<int>(m[0].size());
  std::vector<std::vector<__int128>> a(rows, std::vector<__int128>(cols));
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) a[i][j] = m[i][j];
  int rank = 0;
  for (int c = 0; c < cols && rank < rows; ++c) {
    int p = rank;
    while (p < rows && a[p][c] == 0) ++p;
    if (p == rows) continue;
    std::swap(a[p], a[rank]);
    for (int i = rank + 1; i < rows; ++i) {
      const __int128 f = a[i][c], g = a[rank][c];
      for (int j = c; j < cols; ++j) a[i][j] = a[i][j] * g - a[rank][j] * f;
      // keep numbers small: divide the row by the gcd of its entries
      __int128 h = 0;
      for (int j = c; j < cols; ++j) {
        __int128 x = a[i][j] < 0 ? -a[i][j] : a[i][j];
        while (x) {
          const __int128 t = h % x;
          h = x;
          x = t;
        }
      }
      if (h > 1)
        for (int j = c; j < cols; ++j) a[i][j] /= h;
    }
    ++rank;
  }
  return rank;
}

// det(p1 - p0, ..., pk - p0) for k = dim points after p0 (rows are difference vectors).
inline long long simplex_det(const std::vector<const std::vector<int>*>& p) {
  const int n = static_cast<int>(p.size()) - 1;
  Matrix m(n, std::vector<long long>(n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m[i][j] = (*p[i + 1])[j] - (*p[0])[j];
  return det_exact(std::move(m));
}

// Sorted codes and the parity of the sort (true = odd permutation).
inline bool sort_with_parity(std::vector<IsoVertexCode>& c) {
  bool odd = false;
  for (std::size_t i = 1; i < c.size(); ++i)
    for (std::size_t j = i; j > 0 && c[j - 1] > c[j]; --j) {
      std::swap(c[j - 1], c[j]);
      odd = !odd;
    }
  return odd;
}

// The codimension-1 faces of simplex s with induced orientation: face i drops vertex i and
// carries sign (-1)^i; returned sorted with the sign adjusted for the sort's parity.
struct OrientedFace {
  std::vector<IsoVertexCode> codes;  // sorted
  int sign;                          // +1 / -1
};
inline std::vector<OrientedFace> faces_of(const TableEntry& e, std::size_t s) {
  const int k = e.simplex_dim + 1;
  std::vector<OrientedFace> out;
  for (int i = 0; i < k; ++i) {
    OrientedFace f;
    for (int j = 0; j < k; ++j)
      if (j != i) f.codes.push_back(e.vertices[s * k + j]);
    f.sign = (i % 2 == 0) ? 1 : -1;
    if (sort_with_parity(f.codes)) f.sign = -f.sign;
    out.push_back(std::move(f));
  }
  return out;
}

// A table in tviv's positive convention, which the validators check: the table itself, or, when
// it declares the negative orientation (IJK's NegativeOrient), a copy with every simplex
// reversed. `note` says which, for the report's detail ("" = the table as it is).
class PositiveView {
 public:
  explicit PositiveView(const LookupTable& table) : original_(&table) {
    if (table.orientation == TableOrientation::negative) {
      reversed_ = std::make_unique<LookupTable>(table);
      reverse_orientation(*reversed_);
      note = "checked against the declared negative orientation (every simplex reversed first)";
    } else if (table.orientation == TableOrientation::unoriented) {
      note = "the table declares no orientation (NoOrient); checked as positive";
    }
  }
  const LookupTable& table() const { return reversed_ ? *reversed_ : *original_; }
  std::string note;

 private:
  const LookupTable* original_;
  std::unique_ptr<LookupTable> reversed_;
};

// Geometry of a (polytope, type): iso-vertex midpoints, and which polytope vertices each
// iso-vertex lies on (its edge's endpoints or its vertex).
struct TableGeometry {
  const Polytope* p;
  TableType type;
  std::vector<std::vector<int>> pos;          // midpoint positions
  std::vector<std::vector<int>> lifted;       // interval: in P x [0,1] (w: 0 alpha, 2 beta, 1 vertex)
  std::vector<std::vector<int>> support;      // polytope vertices the iso-vertex lies on
  std::vector<std::uint64_t> facet_mask;      // polytope facets containing the iso-vertex
  std::vector<int> level;                     // interval: 0 alpha, 1 beta, -1 vertex
  TableGeometry(const Polytope& poly, TableType t) : p(&poly), type(t) {
    pos = iso_vertex_midpoints(poly, t);
    std::vector<std::uint64_t> vmask(poly.vertex_count(), 0);
    for (std::size_t f = 0; f < poly.facets.size(); ++f)
      for (int v : poly.facets[f]) vmask[v] |= std::uint64_t{1} << f;
    const int E = poly.edge_count();
    for (int c = 0; c < static_cast<int>(pos.size()); ++c) {
      std::vector<int> sup;
      int lv = -1;
      if (t == TableType::isosurface) {
        sup = {poly.edges[c][0], poly.edges[c][1]};
      } else if (c < 2 * E) {
        sup = {poly.edges[c / 2][0], poly.edges[c / 2][1]};
        lv = c % 2;
      } else {
        sup = {c - 2 * E};
      }
      std::uint64_t m = ~std::uint64_t{0};
      for (int v : sup) m &= vmask[v];
      support.push_back(sup);
      facet_mask.push_back(m);
      level.push_back(lv);
      std::vector<int> l = pos[c];
      l.push_back(lv == 0 ? 0 : lv == 1 ? 2 : 1);
      lifted.push_back(std::move(l));
    }
  }
};

// A volume held exactly as an integer times D! (simplex_det), written as the reduced fraction it
// stands for ("1/6", "-4/3", "2") so that messages need not explain the scaling.
inline std::string scaled_volume_text(long long scaled, int dim) {
  long long factorial = 1;
  for (int k = 2; k <= dim; ++k) factorial *= k;
  long long a = scaled < 0 ? -scaled : scaled, b = factorial;
  while (b) {
    const long long r = a % b;
    a = b;
    b = r;
  }
  const long long g = a ? a : 1;
  const long long num = scaled / g, den = factorial / g;
  return den == 1 ? std::to_string(num) : std::to_string(num) + "/" + std::to_string(den);
}

}  // namespace tviv::validate::detail
