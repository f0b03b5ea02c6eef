#pragma once
// Time slices of the 4D interval volume: the 4-simplices cut by the hyperplane t = c, each cut
// (a tetrahedron or a triangular prism) tetrahedralized so that neighbouring cuts agree, giving
// the interpolated 3D interval volume at time c (the paper's Figure 1).
//
// Vertices with t == c count as below the plane, except when c is the volume's last time
// (`time_end`), where they count as above: a 3-face lying in t = c is then taken from exactly one
// side. A cut point is named by the 4D edge it lies on (or the 4D vertex it coincides with), so
// neighbouring cuts share it exactly. A prism is split with every quadrilateral face divided by
// the diagonal through its smallest-named corner (the rule of Dompierre et al.), which is what
// the neighbour sharing that face does too. Tetrahedra are oriented positively when their
// 4-simplex is (orientation by an exact integer determinant of barycentric coordinates).
#include "tviv/core/meshes.hpp"

namespace tviv {

struct SliceStats {
  std::uint64_t simplices_cut = 0;
  std::uint64_t tets = 0;
  std::uint64_t degenerate_dropped = 0;  // tets with a repeated vertex (ties with t = c)
};

// Throws InputError if c is NaN or outside [time_start, time_end].
TetMesh3 slice_at_time(const SimplexMesh4& mesh, double c, double time_start, double time_end,
                       SliceStats* stats = nullptr);

}  // namespace tviv
