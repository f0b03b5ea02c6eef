#pragma once
// Private: the CGAL dD implementation of hull_boundary_facets, included by table_hull_*.cpp only
// (each instantiates it for one kernel; ~10 s and ~850 MB per translation unit).
#include <CGAL/Triangulation.h>
#include <CGAL/Triangulation_data_structure.h>
#include <CGAL/Triangulation_full_cell.h>
#include <CGAL/Triangulation_vertex.h>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "hull.hpp"

namespace tviv::detail {

template <class K>
void hull_facets_with(int dim, const std::vector<int>& coords, int count,
                      const std::vector<std::uint64_t>& facet_masks, std::vector<int>& out) {
  using Vertex = CGAL::Triangulation_vertex<K, int>;
  using Cell = CGAL::Triangulation_full_cell<K>;
  using Tds = CGAL::Triangulation_data_structure<typename K::Dimension, Vertex, Cell>;
  using Tr = CGAL::Triangulation<K, Tds>;
  using Point = typename Tr::Point;
  out.clear();
  if (count == 0) return;  // no + point: no hull, no facets
  // A nonempty point set here always spans R^dim (a + vertex of the polytope and the points on
  // its dim or more edges, midpoints or + neighbours, span it). A flat one is a bug upstream, not
  // a case with an empty entry: say so instead of returning nothing.
  auto flat = [&](int spanned) {
    return std::logic_error("tviv tables: flat hull: " + std::to_string(count) +
                            " points spanning " + std::to_string(spanned) + " of " +
                            std::to_string(dim) + " dimensions");
  };
  if (count <= dim) throw flat(count - 1);
  Tr tr(dim);
  std::vector<Point> points;
  points.reserve(count);
  std::vector<double> c(dim);
  for (int i = 0; i < count; ++i) {
    for (int j = 0; j < dim; ++j) c[j] = coords[static_cast<std::size_t>(i) * dim + j];
    points.emplace_back(dim, c.begin(), c.end());
  }
  typename Tr::Full_cell_handle hint;
  typename Tr::Vertex_handle last;
  for (int i = 0; i < count; ++i) {
    // One at a time: insert(first, last) would sort spatially and lose the placing order.
    last = last == typename Tr::Vertex_handle() ? tr.insert(points[i]) : tr.insert(points[i], last);
    last->data() = i;
  }
  if (tr.current_dimension() < dim) throw flat(tr.current_dimension());
  auto orient = tr.geom_traits().orientation_d_object();
  std::vector<Point> simplex(dim + 1);
  std::vector<int> idx(dim);
  for (auto cit = tr.full_cells_begin(); cit != tr.full_cells_end(); ++cit) {
    if (!tr.is_infinite(cit)) continue;
    int inf = -1;
    for (int k = 0; k <= dim; ++k)
      if (tr.is_infinite(cit->vertex(k))) inf = k;
    int m = 0;
    std::uint64_t mask = ~std::uint64_t{0};
    for (int k = 0; k <= dim; ++k) {
      if (k == inf) continue;
      idx[m] = cit->vertex(k)->data();
      mask &= facet_masks[idx[m]];
      ++m;
    }
    if (mask != 0) continue;  // lies in a facet of the polytope
    // A hull point strictly inside: the vertex of the finite neighbour opposite this facet.
    auto nb = cit->neighbor(inf);
    const int inner = nb->vertex(cit->mirror_index(inf))->data();
    for (int k = 0; k < dim; ++k) simplex[k] = points[idx[k]];
    simplex[dim] = points[inner];
    const auto o = orient(simplex.begin(), simplex.end());
    if (o == CGAL::ZERO) throw std::logic_error("tviv tables: hull facet through its own inner point");
    // (A 1D hull's facets are single points: nothing to orient.)
    if (o == CGAL::NEGATIVE && dim >= 2) std::swap(idx[0], idx[1]);
    out.insert(out.end(), idx.begin(), idx.end());
  }
}

// Static dimensions for the hot cases (4D: 3-cube intervals, 4-cube isosurfaces, tetrahedron x
// time prisms; 5D: 4-cube intervals), dynamic for the rest.
template <template <class> class KernelOf>
void hull_facets_dispatch(int dim, const std::vector<int>& coords, int count,
                          const std::vector<std::uint64_t>& facet_masks, std::vector<int>& out) {
  switch (dim) {
    case 4: hull_facets_with<KernelOf<CGAL::Dimension_tag<4>>>(dim, coords, count, facet_masks, out); return;
    case 5: hull_facets_with<KernelOf<CGAL::Dimension_tag<5>>>(dim, coords, count, facet_masks, out); return;
    default:
      hull_facets_with<KernelOf<CGAL::Dynamic_dimension_tag>>(dim, coords, count, facet_masks, out);
  }
}

}  // namespace tviv::detail
