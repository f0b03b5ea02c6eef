// The 3D interval volume of one time step from a 3D interval table (see extract.hpp).
#include <unordered_map>

#include "tviv/core/error.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/orientation_predicates.hpp"

namespace tviv {

namespace {
// How a cell's tets are listed (extract.hpp): hexahedra by the grid's handedness, one sign for
// the whole grid (a folded cell's tets come out negative and cancel); tetrahedra by their own
// exact orientation, since prism_local_order reorders their nodes.
int cell_sign(const Grid& grid, CellKind kind, int handedness, const std::array<std::int64_t, 8>& n) {
  if (kind == CellKind::Hexahedron) return handedness;
  return orient3d(node_position(grid, n[0]), node_position(grid, n[1]), node_position(grid, n[2]),
                  node_position(grid, n[3]));
}
}  // namespace

TetMesh3 extract_interval_volume_3d(const Grid& grid, std::span<const double> values, double alpha,
                                    double beta, const IntervalTable& table, double time,
                                    std::vector<VertexKey>* keys) {
  const CellKind kind = cell_kind(grid);
  const int nv = cell_vertex_count(kind);
  const Polytope& poly = table.polytope();
  if (poly.dim != 3 || poly.vertex_count() != nv)
    throw InputError("", "tables", "the 3D interval table's polytope does not match the cells");
  const int handedness = kind == CellKind::Hexahedron ? grid_handedness(grid) : 1;
  TetMesh3 out;
  out.origin = position_origin(grid);  // as the 4D extraction (meshes.hpp)
  if (keys) keys->clear();
  std::unordered_map<VertexKey, std::uint32_t, VertexKeyHash> index;
  std::array<std::int64_t, 8> n{};
  std::array<SpaceTimeNode, 8> st{};
  double f[8];
  for (std::int64_t c = 0; c < cell_count(grid); ++c) {
    cell_nodes(grid, c, std::span<std::int64_t>(n.data(), static_cast<std::size_t>(nv)));
    if (kind == CellKind::Tetrahedron) {
      const auto o = prism_local_order(std::span<const std::int64_t>(n.data(), 4));
      std::copy(o.begin(), o.end(), n.begin());
    }
    for (int v = 0; v < nv; ++v) {
      f[v] = values[static_cast<std::size_t>(n[v])];
      st[v] = static_cast<SpaceTimeNode>(n[v]);
    }
    const std::uint64_t code = interval_case_code(std::span<const double>(f, nv), alpha, beta);
    if (is_trivial_case(code, nv)) continue;
    const auto entry = table.entry(code);
    if (entry->vertices.empty()) continue;
    const int sign = cell_sign(grid, kind, handedness, n);
    for (std::size_t s = 0; s + 4 <= entry->vertices.size(); s += 4) {
      std::array<std::uint32_t, 4> tet;
      for (int j = 0; j < 4; ++j) {
        const VertexKey key = iso_vertex_key(poly, entry->vertices[s + j], st);
        auto [it, inserted] = index.try_emplace(key, static_cast<std::uint32_t>(out.points.size()));
        if (inserted) {
          if (keys) keys->push_back(key);
          const Vec3 a = relative_node_position(grid, static_cast<std::int64_t>(key.a), out.origin);
          const double fa = values[key.a];
          if (key.is_node()) {
            out.points.push_back(a);
            out.f.push_back(fa);
          } else {
            const Vec3 b = relative_node_position(grid, static_cast<std::int64_t>(key.b), out.origin);
            const double iso = key.level ? beta : alpha;
            const double t = edge_parameter(fa, values[key.b], iso);
            Vec3 p;
            for (int k = 0; k < 3; ++k) p[k] = a[k] == b[k] ? a[k] : a[k] + t * (b[k] - a[k]);
            out.points.push_back(p);
            out.f.push_back(iso);
          }
          out.t.push_back(time);
        }
        tet[j] = it->second;
      }
      if (sign < 0) std::swap(tet[2], tet[3]);
      out.tets.push_back(tet);
    }
  }
  return out;
}

}  // namespace tviv
