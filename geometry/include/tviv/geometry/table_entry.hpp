#pragma once
// One lookup-table entry: simplices over iso-vertices, numbered as in IJK's .xit tables.
//
// Iso-vertex codes of an interval-volume (IVOL) entry on a polytope with E edges:
//   c in [0, 2E): on edge c / 2 at isovalue c % 2 (0 = alpha, 1 = beta);
//   c in [2E, 2E + V): at polytope vertex c - 2E (a vertex whose value is inside the interval).
// Iso-vertex codes of an isosurface entry: c in [0, E) is on edge c.
//
// Interval case code: sum over vertices v of digit(v) * 3^v, vertex 0 least significant, with
//   digit 0: f < alpha,  1: alpha <= f < beta,  2: f >= beta.
// Isosurface case code: sum of bit(v) * 2^v with bit 1 for f >= isovalue (the "+" side).
// So a value equal to an isovalue counts as at-or-above it, everywhere in tviv.
#include <cstdint>
#include <vector>

namespace tviv {

using IsoVertexCode = std::uint8_t;

struct TableEntry {
  int simplex_dim = 0;                  // dim of each simplex (D for IVOL, D-1 for isosurface)
  std::vector<IsoVertexCode> vertices;  // (simplex_dim + 1) codes per simplex, concatenated
  std::size_t simplex_count() const {
    return vertices.size() / static_cast<std::size_t>(simplex_dim + 1);
  }
  friend bool operator==(const TableEntry&, const TableEntry&) = default;
};

// Interval digit for a value, with the convention above (alpha <= beta required).
inline int interval_digit(double f, double alpha, double beta) {
  return f < alpha ? 0 : (f < beta ? 1 : 2);
}

}  // namespace tviv
