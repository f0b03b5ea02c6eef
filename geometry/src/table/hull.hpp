#pragma once
// Private: the one place the tables touch CGAL's dD Triangulation. Kept free of CGAL headers so
// that only the three table_hull_*.cpp translation units pay for them.
#include <cstdint>
#include <vector>

namespace tviv::detail {

// The boundary facets of the convex hull of `count` points in R^dim (coordinates row by row,
// integers), inserted one at a time in the given order into a placing triangulation, that do
// not lie in a facet of the polytope: facet_masks[i] has bit k set when point i lies in polytope
// facet k, and a hull facet is skipped when the AND of its points' masks is not zero.
// Each facet is written as `dim` point indices, ordered so that
// det(q1 - q0, ..., q_{dim-1} - q0, x - q0) > 0 for x inside the hull. No points give no facets;
// points spanning less than R^dim throw std::logic_error (the table construction never makes
// them, so an empty entry there would hide a bug).
template <class KernelTag>
void hull_boundary_facets(int dim, const std::vector<int>& coords, int count,
                          const std::vector<std::uint64_t>& facet_masks, std::vector<int>& out);

}  // namespace tviv::detail
