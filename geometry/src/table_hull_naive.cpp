// hull_boundary_facets with plain double arithmetic: CGAL's Cartesian dD base kernel on double
// without any filter, so every predicate is a rounded determinant. A baseline only: it shows what
// the filtered kernel's exactness costs and what its absence breaks.
#include <CGAL/NewKernel_d/Cartesian_base.h>
#include <CGAL/NewKernel_d/Kernel_d_interface.h>
#include <CGAL/NewKernel_d/Wrapper/Cartesian_wrap.h>
#include <CGAL/NewKernel_d/Types/Weighted_point.h>

#include "table/hull_impl.hpp"
#include "tviv/geometry/table_generation.hpp"

namespace tviv::detail {

template <class Dim>
struct NaiveDouble_d
    : CGAL::Kernel_d_interface<CGAL::Cartesian_wrap<CGAL::Cartesian_base_d<double, Dim>,
                                                    NaiveDouble_d<Dim>>> {
  constexpr NaiveDouble_d() {}
  constexpr NaiveDouble_d(int d)
      : CGAL::Kernel_d_interface<CGAL::Cartesian_wrap<CGAL::Cartesian_base_d<double, Dim>,
                                                      NaiveDouble_d<Dim>>>(d) {}
};

template <>
void hull_boundary_facets<HullNaiveDoubleKernel>(int dim, const std::vector<int>& coords, int count,
                                             const std::vector<std::uint64_t>& facet_masks,
                                             std::vector<int>& out) {
  hull_facets_dispatch<NaiveDouble_d>(dim, coords, count, facet_masks, out);
}
}  // namespace tviv::detail
