#pragma once
// The orientation check with what the facet certificate already proved (private to validate/).
//
// Once the certificate has matched a cell's simplices to its table entry (same keys, one sign for
// the cell), each simplex's orientation at the table's vertex positions is the sign of its entry
// simplex there (computed once per entry) times the cell's sign and the grid's handedness, and
// no vertex can be off the cell. `table_sign[s]` carries that product for such simplices (+1 or
// -1) and 0 for every other one (a cell that did not match, a tetrahedral grid, a simplex flat
// at the table's positions): those are judged per simplex, as check_simplex_orientations does.
#include <array>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "tviv/validate/consistency.hpp"

namespace tviv::detail {

// check_simplex_orientations with the certified signs (empty: none) and each simplex's signed
// 4-volume written to `volumes` (empty: not wanted), the one simplex_volume4 gives.
ConsistencyCheck check_simplex_orientations_certified(const SimplexMesh4& mesh,
                                                      const VolumeContext& context,
                                                      VolumeCounts* counts,
                                                      std::span<const std::int8_t> table_sign,
                                                      std::span<double> volumes);

// Sign of det(p1 - p0, ..., p4 - p0) for integer points whose differences are at most 2^20 in
// magnitude (one cell's table positions, doubled), exactly, in 128-bit integers: 4!
// products of entries below 2^21 stay far below 2^127.
inline int small_integer_orientation(const std::array<std::array<std::int64_t, 4>, 5>& p) {
  __int128 m[4][4];
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 4; ++c) m[i][c] = p[static_cast<std::size_t>(i + 1)][static_cast<std::size_t>(c)] - p[0][static_cast<std::size_t>(c)];
  auto minor2 = [&](int r, int a, int b) { return m[r][a] * m[r + 1][b] - m[r][b] * m[r + 1][a]; };
  // Laplace expansion along rows 0-1 against rows 2-3 (complementary 2x2 minors).
  const __int128 det = minor2(0, 0, 1) * minor2(2, 2, 3) - minor2(0, 0, 2) * minor2(2, 1, 3) +
                       minor2(0, 0, 3) * minor2(2, 1, 2) + minor2(0, 1, 2) * minor2(2, 0, 3) -
                       minor2(0, 1, 3) * minor2(2, 0, 2) + minor2(0, 2, 3) * minor2(2, 0, 1);
  return (det > 0) - (det < 0);
}

}  // namespace tviv::detail
