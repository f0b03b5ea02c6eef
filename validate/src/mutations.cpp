#include "tviv/validate/mutations.hpp"

#include <map>
#include <set>
#include <stdexcept>
#include <variant>

#include "tviv/core/grid.hpp"
#include "tviv/geometry/boundary.hpp"

namespace tviv {
namespace {

// The 3-faces used by exactly one simplex of the mesh: a cell's outer faces.
std::set<std::array<std::uint32_t, 4>> faces_used_once(const SimplexMesh4& m) {
  std::set<std::array<std::uint32_t, 4>> once;
  const auto fs = sorted_facets(m);
  for (std::size_t a = 0; a < fs.size();) {
    std::size_t b = a + 1;
    while (b < fs.size() && fs[b].v == fs[a].v) ++b;
    if (b - a == 1) once.insert(fs[a].v);
    a = b;
  }
  return once;
}

}  // namespace

std::optional<RetriangulatedCell> retriangulate_cell_mirrored(const SimplexMesh4& mesh,
                                                              const TimeSeries& series,
                                                              double alpha, double beta,
                                                              const IntervalTable& table) {
  const auto* grid = std::get_if<RegularGrid>(&series.grid());
  if (!grid) throw std::invalid_argument("retriangulate_cell_mirrored: needs a regular grid");
  const Polytope& cube = table.polytope();
  const std::int64_t N = node_count(*grid);
  const auto v0 = series.values(0), v1 = series.values(1);
  std::map<std::array<int, 2>, int> edge_index;
  for (int e = 0; e < cube.edge_count(); ++e) edge_index[cube.edges[e]] = e;
  std::map<VertexKey, std::uint32_t> index;
  for (std::uint32_t i = 0; i < mesh.keys.size(); ++i) index[mesh.keys[i]] = i;
  // A code of the mirrored cell (x reflected: vertex v <-> v ^ 1) back in this cell's numbering.
  auto unmirror = [&](int c) {
    const int two_e = 2 * cube.edge_count();
    if (c >= two_e) return two_e + ((c - two_e) ^ 1);
    const auto e = cube.edges[c / 2];
    std::array<int, 2> m{e[0] ^ 1, e[1] ^ 1};
    if (m[0] > m[1]) std::swap(m[0], m[1]);
    return 2 * edge_index.at(m) + c % 2;
  };
  const Index3 d = grid->dims;
  for (std::int64_t cell = 0; cell < cell_count(*grid); ++cell) {
    const std::int64_t i = cell % (d[0] - 1), j = cell / (d[0] - 1) % (d[1] - 1),
                       k = cell / ((d[0] - 1) * (d[1] - 1));
    if (i == 0 || j == 0 || k == 0 || i == d[0] - 2 || j == d[1] - 2 || k == d[2] - 2) continue;
    std::array<std::int64_t, 8> nodes;
    cell_nodes(*grid, cell, nodes);
    std::array<double, 16> vals, mirrored;
    std::array<SpaceTimeNode, 16> st;
    for (int v = 0; v < 16; ++v) {
      vals[v] = (v < 8 ? v0 : v1)[static_cast<std::size_t>(nodes[v & 7])];
      st[v] = space_time_node(nodes[v & 7], static_cast<std::size_t>(v >> 3), N);
    }
    for (int v = 0; v < 16; ++v) mirrored[v] = vals[v ^ 1];
    if (is_trivial_case(interval_case_code(vals, alpha, beta), 16)) continue;
    const auto entry = table.entry(interval_case_code(mirrored, alpha, beta));
    std::vector<std::array<std::uint32_t, 5>> replacement;
    bool missing = false;
    for (std::size_t s = 0; s + 5 <= entry->vertices.size() && !missing; s += 5) {
      std::array<std::uint32_t, 5> sx;
      for (int q = 0; q < 5; ++q) {
        const auto it = index.find(iso_vertex_key(cube, unmirror(entry->vertices[s + q]), st));
        if (it == index.end()) missing = true;
        else sx[q] = it->second;
      }
      std::swap(sx[3], sx[4]);  // the mirror reverses orientation
      replacement.push_back(sx);
    }
    // A mirror image has the same crossing points: a missing one is a table error, not a case.
    if (missing) throw std::logic_error("mirrored table entry uses a point the volume lacks");
    SimplexMesh4 original_cell, new_cell;
    original_cell.points = new_cell.points = mesh.points;
    for (std::size_t s = 0; s < mesh.simplices.size(); ++s)
      if (mesh.simplex_cell[s] == static_cast<std::uint64_t>(cell))
        original_cell.simplices.push_back(mesh.simplices[s]);
    new_cell.simplices = replacement;
    if (faces_used_once(original_cell) == faces_used_once(new_cell)) continue;
    RetriangulatedCell out;
    out.cell = cell;
    out.mesh = mesh;
    out.mesh.simplices.clear();
    out.mesh.simplex_cell.clear();
    for (std::size_t s = 0; s < mesh.simplices.size(); ++s)
      if (mesh.simplex_cell[s] != static_cast<std::uint64_t>(cell)) {
        out.mesh.simplices.push_back(mesh.simplices[s]);
        out.mesh.simplex_cell.push_back(mesh.simplex_cell[s]);
      }
    for (const auto& sx : replacement) {
      out.mesh.simplices.push_back(sx);
      out.mesh.simplex_cell.push_back(static_cast<std::uint64_t>(cell));
    }
    return out;
  }
  return std::nullopt;
}

}  // namespace tviv
