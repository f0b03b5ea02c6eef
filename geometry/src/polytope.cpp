// The polytopes of polytope.hpp, built from their documented vertex and edge orders.
#include "tviv/geometry/polytope.hpp"

#include <algorithm>
#include <stdexcept>

#include "tviv/core/error.hpp"

namespace tviv {

namespace {
void require_dim(int dim, int max_dim, const char* what) {
  if (dim < 1 || dim > max_dim)
    throw InputError("", "", std::string(what) + " dimension must be 1.." +
                                 std::to_string(max_dim) + ", got " + std::to_string(dim));
}
}  // namespace

Polytope make_cube(int dim) {
  require_dim(dim, 6, "cube");
  Polytope p;
  p.name = "cube";
  p.dim = dim;
  const int n = 1 << dim;
  for (int i = 0; i < n; ++i) {
    std::vector<int> c(dim);
    for (int j = 0; j < dim; ++j) c[j] = 2 * ((i >> j) & 1);
    p.vertices.push_back(std::move(c));
  }
  for (int j = 0; j < dim; ++j)
    for (int i = 0; i < n; ++i)
      if (!((i >> j) & 1)) p.edges.push_back({i, i | (1 << j)});
  // Facets by axis, then side 0 before side 2.
  for (int j = 0; j < dim; ++j)
    for (int side = 0; side < 2; ++side) {
      std::vector<int> f;
      for (int i = 0; i < n; ++i)
        if (((i >> j) & 1) == side) f.push_back(i);
      p.facets.push_back(std::move(f));
    }
  return p;
}

Polytope make_simplex(int dim) {
  require_dim(dim, 6, "simplex");
  Polytope p;
  p.name = "simplex";
  p.dim = dim;
  for (int i = 0; i <= dim; ++i) {
    std::vector<int> c(dim, 0);
    if (i > 0) c[i - 1] = 2;
    p.vertices.push_back(std::move(c));
  }
  for (int i = 0; i <= dim; ++i)
    for (int j = i + 1; j <= dim; ++j) p.edges.push_back({i, j});
  // Facet k is the one opposite vertex k.
  for (int k = 0; k <= dim; ++k) {
    std::vector<int> f;
    for (int i = 0; i <= dim; ++i)
      if (i != k) f.push_back(i);
    p.facets.push_back(std::move(f));
  }
  return p;
}

Polytope make_prism(const Polytope& base) {
  if (base.dim < 1 || base.vertices.empty())
    throw InputError("", "", "prism base must be a polytope of dimension >= 1");
  require_dim(base.dim + 1, 7, "prism");
  Polytope p;
  p.name = "prism";
  p.dim = base.dim + 1;
  const int n = base.vertex_count();
  for (int layer = 0; layer < 2; ++layer)
    for (const auto& v : base.vertices) {
      std::vector<int> c = v;
      c.push_back(2 * layer);
      p.vertices.push_back(std::move(c));
    }
  for (int layer = 0; layer < 2; ++layer)
    for (const auto& e : base.edges) p.edges.push_back({e[0] + layer * n, e[1] + layer * n});
  for (int v = 0; v < n; ++v) p.edges.push_back({v, v + n});
  // Facets: each base facet times [0, 1] (in the base's facet order), then the bottom (layer 0)
  // and the top (layer 1).
  for (const auto& f : base.facets) {
    std::vector<int> g = f;
    for (int v : f) g.push_back(v + n);
    p.facets.push_back(std::move(g));
  }
  for (int layer = 0; layer < 2; ++layer) {
    std::vector<int> g;
    for (int v = 0; v < n; ++v) g.push_back(v + layer * n);
    p.facets.push_back(std::move(g));
  }
  return p;
}

}  // namespace tviv
