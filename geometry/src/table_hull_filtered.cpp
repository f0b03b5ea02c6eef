// hull_boundary_facets with CGAL::Epick_d (filtered exact predicates).
#include <CGAL/Epick_d.h>

#include "table/hull_impl.hpp"
#include "tviv/geometry/table_generation.hpp"

namespace tviv::detail {
template <>
void hull_boundary_facets<HullFilteredExactKernel>(int dim, const std::vector<int>& coords, int count,
                                               const std::vector<std::uint64_t>& facet_masks,
                                               std::vector<int>& out) {
  hull_facets_dispatch<CGAL::Epick_d>(dim, coords, count, facet_masks, out);
}
}  // namespace tviv::detail
