// hull_boundary_facets with CGAL::Epeck_d (lazy exact numbers).
#include <CGAL/Epeck_d.h>

#include "table/hull_impl.hpp"
#include "tviv/geometry/table_generation.hpp"

namespace tviv::detail {
template <>
void hull_boundary_facets<HullExactKernel>(int dim, const std::vector<int>& coords, int count,
                                       const std::vector<std::uint64_t>& facet_masks,
                                       std::vector<int>& out) {
  hull_facets_dispatch<CGAL::Epeck_d>(dim, coords, count, facet_masks, out);
}
}  // namespace tviv::detail
