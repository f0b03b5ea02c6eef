#pragma once
// Convex polytopes the lookup tables are built for. Coordinates are integers 0 or 2 so that
// edge midpoints are integers and hull inputs are exact (as in IJK).
//
// Cube of dimension d: vertex i has coordinate 2 * bit_j(i) on axis j.
// Cube edge order: by direction j = 0..d-1, then by the lower vertex i (bit j of i clear) in
//   increasing order; edge = (i, i | 1 << j).
// Simplex of dimension d: vertex 0 at the origin, vertex i (i >= 1) at 2 * e_{i-1}; edges (i, j),
//   i < j, in lexicographic order.
// Prism base x [0, 1]: vertex v + layer * n (n = base vertex count) at (base coords, 2 * layer);
//   edges: the base edges in layer 0, then in layer 1, then the vertical edges v = 0..n-1.
// Facet orders: cube by axis j, then side (coordinate 0 before 2); simplex facet k is the one
//   opposite vertex k; prism: each base facet x [0, 1] in the base's order, then the bottom
//   (layer 0), then the top (layer 1).
// Dimensions: cubes and simplices 1..6, prisms up to 7 (InputError otherwise).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tviv {

struct Polytope {
  std::string name;  // "cube", "simplex", "prism"
  int dim = 0;
  std::vector<std::vector<int>> vertices;    // integer coordinates, dim each
  std::vector<std::array<int, 2>> edges;     // vertex pairs, lower index first
  std::vector<std::vector<int>> facets;      // vertex index lists of the (dim-1)-faces
  int vertex_count() const { return static_cast<int>(vertices.size()); }
  int edge_count() const { return static_cast<int>(edges.size()); }
};

Polytope make_cube(int dim);
Polytope make_simplex(int dim);
Polytope make_prism(const Polytope& base);

}  // namespace tviv
