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
#include <cstddef>
#include <vector>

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

// The slice at time step `step` (at time `time`) read combinatorially from the vertices' keys:
// the 3-faces whose four vertices are on the step (grid nodes of the step, crossings on its
// spatial edges), each from the simplex on the later side, or on the earlier side when `last`
// (the volume's last step). This is the 4D table's facet at the step, which is the 3D table's
// entry there. The geometric slice_at_time at t_k differs where a crossing on a time edge sits
// at parameter 0 or 1 (a value equal to an isovalue): such a vertex is at t_k but on no step,
// so slice_at_time also takes the flat or mutually cancelling faces it spans (same volume, more
// tets, other keys), and this does not. `keys` (optional) gets each output vertex's key.
// Throws InputError when node_count is 0 or the mesh has no keys.
TetMesh3 slice_at_step(const SimplexMesh4& mesh, std::size_t step, double time,
                       std::uint64_t node_count, bool last, SliceStats* stats = nullptr,
                       std::vector<VertexKey>* keys = nullptr);

}  // namespace tviv
