// The named mutations of the catalog (mutations.hpp). Each applies one defect to a copy of the
// correct subject; where it goes is picked among explicit candidates by the seed alone.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "tviv/core/grid.hpp"
#include "tviv/validate/mutations.hpp"

namespace tviv {
namespace {

using Subject = MutationSubject;

// splitmix64: a fixed, portable mix of (seed, salt), so that each mutation draws its own place.
std::uint64_t mix(std::uint64_t seed, std::uint64_t salt) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + salt + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

template <class T>
const T& pick(const std::vector<T>& candidates, std::uint64_t seed, std::uint64_t salt,
              const char* what) {
  if (candidates.empty()) throw std::logic_error(std::string("mutation catalog: no place for ") + what);
  return candidates[mix(seed, salt) % candidates.size()];
}

// --- Table entries ---------------------------------------------------------------------------

// The polytope elements (vertex sets) an iso-vertex code lies on: its edge, or its vertex.
std::vector<int> code_support(const Polytope& p, int code) {
  const int two_e = 2 * p.edge_count();
  if (code >= two_e) return {code - two_e};
  return {p.edges[code / 2][0], p.edges[code / 2][1]};
}

// Does simplex k of the entry have a 3-vertex face on one facet of the polytope?
bool touches_polytope_facet(const Polytope& p, const TableEntry& e, std::size_t k) {
  const int n = e.simplex_dim + 1;
  for (int skip = 0; skip < n; ++skip)
    for (const auto& facet : p.facets) {
      bool all = true;
      for (int i = 0; i < n && all; ++i) {
        if (i == skip) continue;
        for (int v : code_support(p, e.vertices[k * n + i]))
          all = all && std::find(facet.begin(), facet.end(), v) != facet.end();
      }
      if (all) return true;
    }
  return false;
}

struct EntrySimplex {
  std::uint64_t code;
  std::size_t simplex;
};

// Determinant of simplex k (3D entries) at the iso-vertices' midpoint positions: 0 for the
// vertical simplices of interval tables (table_generation.hpp), which carry no volume.
long long midpoint_det3(const LookupTable& t, const TableEntry& e, std::size_t k) {
  static const auto mid = iso_vertex_midpoints(t.polytope, TableType::interval);
  const auto& p0 = mid[e.vertices[k * 4]];
  long long m[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[r][c] = mid[e.vertices[k * 4 + r + 1]][c] - p0[c];
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

// Non-vertical simplices (positive determinant at midpoints) of entries with two or more
// simplices that have a face on the polytope's boundary (so that a change to them shows on a
// facet shared with a neighbour, and in the entry's volume).
std::vector<EntrySimplex> boundary_simplices(const LookupTable& t) {
  if (t.polytope.dim != 3) throw std::logic_error("mutation catalog: table mutations need a 3D table");
  std::vector<EntrySimplex> out;
  for (std::size_t c = 0; c < t.entries.size(); ++c)
    if (t.entries[c].simplex_count() >= 2)
      for (std::size_t k = 0; k < t.entries[c].simplex_count(); ++k)
        if (touches_polytope_facet(t.polytope, t.entries[c], k) && midpoint_det3(t, t.entries[c], k) > 0)
          out.push_back({c, k});
  return out;
}

// The mirror that swaps the first two axes (a reflection of any polytope of polytope.hpp): the
// vertex permutation, and its action on case codes and iso-vertex codes.
int mirror_vertex(const Polytope& p, int v) {
  std::vector<int> c = p.vertices[v];
  std::swap(c[0], c[1]);
  for (int w = 0; w < p.vertex_count(); ++w)
    if (p.vertices[w] == c) return w;
  throw std::logic_error("mirror_vertex: no mirrored vertex");
}
std::uint64_t mirror_case(const Polytope& p, std::uint64_t code) {
  std::vector<int> d = case_digits(p, TableType::interval, code), m(d.size());
  for (std::size_t v = 0; v < d.size(); ++v) m[v] = d[mirror_vertex(p, static_cast<int>(v))];
  return case_code_of(m, TableType::interval);
}
IsoVertexCode mirror_code(const Polytope& p, int c) {
  const int two_e = 2 * p.edge_count();
  if (c >= two_e) return static_cast<IsoVertexCode>(two_e + mirror_vertex(p, c - two_e));
  std::array<int, 2> m{mirror_vertex(p, p.edges[c / 2][0]), mirror_vertex(p, p.edges[c / 2][1])};
  if (m[0] > m[1]) std::swap(m[0], m[1]);
  for (int e = 0; e < p.edge_count(); ++e)
    if (p.edges[e] == m) return static_cast<IsoVertexCode>(2 * e + c % 2);
  throw std::logic_error("mirror_code: no mirrored edge");
}

// The entry of the mirrored case mapped back into this case's numbering: the same region with
// its faces triangulated in another vertex order (the mirror reverses orientation: last two
// codes swapped).
TableEntry mirrored_back(const LookupTable& t, std::uint64_t code) {
  TableEntry e = t.entries[mirror_case(t.polytope, code)];
  const int n = e.simplex_dim + 1;
  for (auto& c : e.vertices) c = mirror_code(t.polytope, c);
  for (std::size_t k = 0; k < e.simplex_count(); ++k) std::swap(e.vertices[k * n + n - 2], e.vertices[k * n + n - 1]);
  return e;
}

// Faces (sorted code triples) used once in an entry.
std::set<std::vector<int>> entry_boundary(const TableEntry& e) {
  const int n = e.simplex_dim + 1;
  std::map<std::vector<int>, int> uses;
  for (std::size_t k = 0; k < e.simplex_count(); ++k)
    for (int skip = 0; skip < n; ++skip) {
      std::vector<int> f;
      for (int i = 0; i < n; ++i)
        if (i != skip) f.push_back(e.vertices[k * n + i]);
      std::sort(f.begin(), f.end());
      ++uses[f];
    }
  std::set<std::vector<int>> once;
  for (const auto& [f, u] : uses)
    if (u == 1) once.insert(f);
  return once;
}

std::vector<Mutation> table_mutations() {
  using T = MutationStage;
  std::vector<Mutation> m;
  auto add = [&](std::string name, std::string what, auto f) {
    m.push_back({std::move(name), T::table, MutationInput::table, "", std::move(what),
                 [f](const Subject& c, std::uint64_t seed) {
                   Subject s = c;
                   f(s.table, seed);
                   return s;
                 }});
  };
  add("table.simplex-dropped", "one simplex (with a face on the cell's boundary) dropped from an entry",
      [](LookupTable& t, std::uint64_t seed) {
        const auto [code, k] = pick(boundary_simplices(t), seed, 1, "a dropped table simplex");
        auto& v = t.entries[code].vertices;
        const int n = t.entries[code].simplex_dim + 1;
        v.erase(v.begin() + std::ptrdiff_t(k * n), v.begin() + std::ptrdiff_t(k * n + n));
      });
  add("table.codes-swapped", "two codes of one simplex swapped (its orientation flipped)",
      [](LookupTable& t, std::uint64_t seed) {
        const auto [code, k] = pick(boundary_simplices(t), seed, 2, "a flipped table simplex");
        const int n = t.entries[code].simplex_dim + 1;
        std::swap(t.entries[code].vertices[k * n], t.entries[code].vertices[k * n + 1]);
      });
  add("table.simplex-duplicated", "one simplex of an entry listed twice",
      [](LookupTable& t, std::uint64_t seed) {
        const auto [code, k] = pick(boundary_simplices(t), seed, 3, "a duplicated table simplex");
        auto& v = t.entries[code].vertices;
        const int n = t.entries[code].simplex_dim + 1;
        const std::vector<IsoVertexCode> copy(v.begin() + std::ptrdiff_t(k * n), v.begin() + std::ptrdiff_t(k * n + n));
        v.insert(v.end(), copy.begin(), copy.end());
      });
  add("table.vertex-code-changed",
      "one code of a simplex replaced by another iso-vertex of the same entry (a vertex moved)",
      [](LookupTable& t, std::uint64_t seed) {
        const auto [code, k] = pick(boundary_simplices(t), seed, 4, "a changed table code");
        auto& e = t.entries[code];
        const int n = e.simplex_dim + 1;
        std::set<int> used(e.vertices.begin(), e.vertices.end());
        for (int i = 0; i < n; ++i) used.erase(e.vertices[k * n + i]);
        if (used.empty()) throw std::logic_error("mutation catalog: entry has no other iso-vertex");
        e.vertices[k * n + n - 1] = static_cast<IsoVertexCode>(*used.begin());
      });
  add("table.mirrored-triangulation",
      "an entry replaced by its mirrored case's entry mapped back (same region, faces triangulated "
      "in another vertex order)",
      [](LookupTable& t, std::uint64_t seed) {
        std::vector<std::uint64_t> codes;
        for (std::uint64_t c = 0; c < t.entries.size(); ++c)
          if (entry_boundary(mirrored_back(t, c)) != entry_boundary(t.entries[c])) codes.push_back(c);
        const std::uint64_t code = pick(codes, seed, 5, "a mirrored triangulation");
        t.entries[code] = mirrored_back(t, code);
      });
  add("table.mirrored-case-entry",
      "an entry replaced by the entry of its mirrored case, not mapped back (the mirror image region)",
      [](LookupTable& t, std::uint64_t seed) {
        std::vector<std::uint64_t> codes;
        for (std::uint64_t c = 0; c < t.entries.size(); ++c) {
          const std::uint64_t mc = mirror_case(t.polytope, c);
          if (mc != c && t.entries[mc].simplex_count() > 0 && !(t.entries[mc] == t.entries[c])) codes.push_back(c);
        }
        const std::uint64_t code = pick(codes, seed, 6, "a mirrored-case entry");
        t.entries[code] = t.entries[mirror_case(t.polytope, code)];
      });
  return m;
}

// --- The 4D volume, its slices and boundary pieces -------------------------------------------

std::int64_t nodes_of(const Subject& s) { return node_count(*s.volume->context.grid); }
std::size_t step_of(const Subject& s, SpaceTimeNode n) { return static_cast<std::size_t>(n / static_cast<SpaceTimeNode>(nodes_of(s))); }
std::int64_t spatial_of(const Subject& s, SpaceTimeNode n) { return static_cast<std::int64_t>(n % static_cast<SpaceTimeNode>(nodes_of(s))); }

int vertices_at_time(const SimplexMesh4& m, std::size_t s, double t) {
  int n = 0;
  for (auto v : m.simplices[s]) n += m.points[v][3] == t;
  return n;
}

// Simplices with no 3-face in t1 or t2: they add nothing to the slices there.
std::vector<std::size_t> inner_simplices(const SimplexMesh4& m) {
  std::vector<std::size_t> out;
  for (std::size_t s = 0; s < m.simplices.size(); ++s)
    if (vertices_at_time(m, s, 0.0) < 4 && vertices_at_time(m, s, 1.0) < 4) out.push_back(s);
  return out;
}

void erase_simplex(SimplexMesh4& m, std::size_t s) {
  m.simplices.erase(m.simplices.begin() + std::ptrdiff_t(s));
  m.simplex_cell.erase(m.simplex_cell.begin() + std::ptrdiff_t(s));
}

bool interior_node(const Subject& s, std::int64_t n) {
  const auto* g = std::get_if<RegularGrid>(s.volume->context.grid.get());
  const std::int64_t i = n % g->dims[0], j = n / g->dims[0] % g->dims[1], k = n / (g->dims[0] * g->dims[1]);
  return i > 0 && j > 0 && k > 0 && i < g->dims[0] - 1 && j < g->dims[1] - 1 && k < g->dims[2] - 1;
}

// Alpha crossings on spatial edges at step `step` (both key nodes at that step), off the grid
// boundary.
std::vector<std::uint32_t> alpha_crossings_at(const Subject& s, std::size_t step) {
  std::vector<std::uint32_t> out;
  const SimplexMesh4& m = s.mesh;
  for (std::uint32_t v = 0; v < m.keys.size(); ++v) {
    const VertexKey& k = m.keys[v];
    if (k.is_node() || k.level != 0 || step_of(s, k.a) != step || step_of(s, k.b) != step) continue;
    if (interior_node(s, spatial_of(s, k.a)) && interior_node(s, spatial_of(s, k.b))) out.push_back(v);
  }
  return out;
}

// Case code of space-time cell `cell` of the first step pair.
std::uint64_t cell_case(const Subject& s, std::uint64_t cell) {
  const Grid& grid = s.volume->series.grid();
  const auto v0 = s.volume->series.values(0), v1 = s.volume->series.values(1);
  std::array<std::int64_t, 8> nodes;
  cell_nodes(grid, static_cast<std::int64_t>(cell), nodes);
  std::array<double, 16> vals;
  for (int v = 0; v < 16; ++v) vals[v] = (v < 8 ? v0 : v1)[static_cast<std::size_t>(nodes[v & 7])];
  return interval_case_code(vals, s.volume->alpha, s.volume->beta);
}

std::vector<Mutation> volume_mutations() {
  using T = MutationStage;
  std::vector<Mutation> m;
  auto add = [&](std::string name, T stage, std::string volume, std::string what, auto f) {
    m.push_back({std::move(name), stage, MutationInput::volume, std::move(volume), std::move(what),
                 [f](const Subject& c, std::uint64_t seed) {
                   Subject s = c;
                   f(s, seed);
                   return s;
                 }});
  };
  add("volume.simplex-dropped", T::volume, "linear", "one simplex (with no 3-face in t1 or t2) dropped",
      [](Subject& s, std::uint64_t seed) { erase_simplex(s.mesh, pick(inner_simplices(s.mesh), seed, 11, "a dropped simplex")); });
  add("volume.simplex-duplicated", T::volume, "linear", "one simplex (no 3-face in t1 or t2) listed twice",
      [](Subject& s, std::uint64_t seed) {
        const std::size_t k = pick(inner_simplices(s.mesh), seed, 12, "a duplicated simplex");
        s.mesh.simplices.push_back(s.mesh.simplices[k]);
        s.mesh.simplex_cell.push_back(s.mesh.simplex_cell[k]);
      });
  add("volume.simplex-flipped", T::volume, "linear", "one simplex (no 3-face in t1 or t2) with two vertices swapped",
      [](Subject& s, std::uint64_t seed) {
        auto& sx = s.mesh.simplices[pick(inner_simplices(s.mesh), seed, 13, "a flipped simplex")];
        std::swap(sx[0], sx[1]);
      });
  add("volume.all-flipped", T::volume, "linear", "every simplex with two vertices swapped (the whole volume inside out)",
      [](Subject& s, std::uint64_t) {
        for (auto& sx : s.mesh.simplices) std::swap(sx[0], sx[1]);
      });
  add("volume.vertex-off-edge", T::volume, "linear",
      "an alpha crossing on a time edge moved off its edge (by 5 % of the grid spacing in x)",
      [](Subject& s, std::uint64_t seed) {
        std::vector<std::uint32_t> cands;
        for (std::uint32_t v = 0; v < s.mesh.keys.size(); ++v) {
          const VertexKey& k = s.mesh.keys[v];
          if (!k.is_node() && k.level == 0 && spatial_of(s, k.a) == spatial_of(s, k.b) &&
              interior_node(s, spatial_of(s, k.a)))
            cands.push_back(v);
        }
        const auto* g = std::get_if<RegularGrid>(s.volume->context.grid.get());
        s.mesh.points[pick(cands, seed, 14, "a vertex on a time edge")][0] += 0.05 * g->spacing[0];
      });
  add("volume.vertex-key-changed", T::volume, "linear",
      "the key of an interior grid node at t1 renamed to another interior node (coordinates kept)",
      [](Subject& s, std::uint64_t seed) {
        std::set<VertexKey> used(s.mesh.keys.begin(), s.mesh.keys.end());
        std::vector<std::uint32_t> cands;
        for (std::uint32_t v = 0; v < s.mesh.keys.size(); ++v) {
          const VertexKey& k = s.mesh.keys[v];
          if (k.is_node() && step_of(s, k.a) == 0 && interior_node(s, spatial_of(s, k.a))) cands.push_back(v);
        }
        const std::uint32_t v = pick(cands, seed, 15, "a node key");
        // The next interior node at the same step that the volume does not use.
        for (SpaceTimeNode n = s.mesh.keys[v].a + 1; n < static_cast<SpaceTimeNode>(nodes_of(s)); ++n)
          if (interior_node(s, static_cast<std::int64_t>(n)) && !used.count(VertexKey{n, n, 0})) {
            s.mesh.keys[v] = VertexKey{n, n, 0};
            return;
          }
        throw std::logic_error("mutation catalog: no unused interior node");
      });
  add("volume.simplex-from-another-cell", T::volume, "linear",
      "one simplex replaced by the same simplex of another cell with the same case (a translate)",
      [](Subject& s, std::uint64_t seed) {
        // Simplices by cell, in order; cells by case.
        std::map<std::uint64_t, std::vector<std::size_t>> by_cell;
        for (std::size_t k = 0; k < s.mesh.simplices.size(); ++k) by_cell[s.mesh.simplex_cell[k]].push_back(k);
        std::map<std::uint64_t, std::vector<std::uint64_t>> by_case;
        for (const auto& [cell, list] : by_cell) by_case[cell_case(s, cell)].push_back(cell);
        const auto inner = inner_simplices(s.mesh);
        const std::set<std::size_t> inner_set(inner.begin(), inner.end());
        std::vector<std::pair<std::size_t, std::size_t>> cands;  // (simplex, replacement)
        for (const auto& [code, cells] : by_case)
          if (cells.size() >= 2) {
            const auto& a = by_cell[cells[0]];
            const auto& b = by_cell[cells[1]];
            for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
              if (inner_set.count(a[i]) && inner_set.count(b[i])) cands.emplace_back(a[i], b[i]);
          }
        const auto [k, r] = pick(cands, seed, 16, "two cells of one case");
        s.mesh.simplices[k] = s.mesh.simplices[r];
      });
  add("volume.cell-retriangulated", T::volume, "linear",
      "one cell triangulated by its x-mirrored case's entry mapped back (retriangulate_cell_mirrored)",
      [](Subject& s, std::uint64_t) {
        const auto r = retriangulate_cell_mirrored(s.mesh, s.volume->series, s.volume->alpha, s.volume->beta,
                                                   *s.fixtures->table4);
        if (!r) throw std::logic_error("mutation catalog: no cell to retriangulate");
        s.mesh = r->mesh;
      });
  add("volume.zero-volume-simplex-added", T::volume, "linear",
      "a simplex over five alpha crossings in the plane t = t1 added (zero 4-volume)",
      [](Subject& s, std::uint64_t seed) {
        const auto c = alpha_crossings_at(s, 0);
        if (c.size() < 5) throw std::logic_error("mutation catalog: too few crossings at t1");
        const std::size_t first = mix(seed, 17) % (c.size() - 4 * (c.size() / 5));
        std::array<std::uint32_t, 5> sx;
        for (int i = 0; i < 5; ++i) sx[i] = c[first + i * (c.size() / 5)];  // spread apart
        s.mesh.simplices.push_back(sx);
        s.mesh.simplex_cell.push_back(0);
      });
  add("volume.plateau-simplex-dropped", T::volume, "plateau",
      "one simplex dropped inside the plateau at alpha (all five vertices grid nodes with f = alpha)",
      [](Subject& s, std::uint64_t seed) {
        std::vector<std::size_t> cands;
        for (std::size_t k = 0; k < s.mesh.simplices.size(); ++k) {
          bool all = true;
          for (auto v : s.mesh.simplices[k])
            all = all && s.mesh.keys[v].is_node() && s.mesh.values[v] == s.volume->alpha;
          if (all) cands.push_back(k);
        }
        erase_simplex(s.mesh, pick(cands, seed, 18, "a plateau simplex"));
      });
  // Slices.
  add("slice.time-face-simplex-dropped", T::slice, "linear",
      "one simplex with a 3-face in t1 dropped (a tetrahedron missing from the slice at t1)",
      [](Subject& s, std::uint64_t seed) {
        std::vector<std::size_t> cands;
        for (std::size_t k = 0; k < s.mesh.simplices.size(); ++k) {
          if (vertices_at_time(s.mesh, k, 0.0) != 4) continue;
          std::array<std::array<double, 3>, 4> f;
          int n = 0;
          for (auto v : s.mesh.simplices[k])
            if (s.mesh.points[v][3] == 0.0) f[n++] = {s.mesh.points[v][0], s.mesh.points[v][1], s.mesh.points[v][2]};
          if (tet_volume3(f[0], f[1], f[2], f[3]) != 0) cands.push_back(k);  // a tetrahedron of the slice
        }
        erase_simplex(s.mesh, pick(cands, seed, 21, "a simplex on t1"));
      });
  add("slice.vertex-moved-along-edge", T::slice, "linear",
      "an alpha crossing at t2 moved along its edge by 20 % of the edge (a slice tetrahedron moved)",
      [](Subject& s, std::uint64_t seed) {
        const std::uint32_t v = pick(alpha_crossings_at(s, 1), seed, 22, "a crossing at t2");
        const VertexKey k = s.mesh.keys[v];
        const Vec3 a = relative_node_position(*s.volume->context.grid, spatial_of(s, k.a), s.mesh.origin);
        const Vec3 b = relative_node_position(*s.volume->context.grid, spatial_of(s, k.b), s.mesh.origin);
        auto& p = s.mesh.points[v];
        // Towards the farther end, so that it stays on the edge.
        double da = 0, db = 0;
        for (int c = 0; c < 3; ++c) da += std::abs(p[c] - a[c]), db += std::abs(p[c] - b[c]);
        const Vec3 to = da > db ? a : b;
        for (int c = 0; c < 3; ++c) p[c] += 0.2 * (to[c] - (da > db ? b[c] : a[c]));
      });
  add("boundary.alpha-vertex-slid", T::boundary, "linear",
      "an alpha crossing at t1 slid within the (planar) alpha surface by two grid spacings, folding it over "
      "its neighbours",
      [](Subject& s, std::uint64_t seed) {
        const std::uint32_t v = pick(alpha_crossings_at(s, 0), seed, 23, "a crossing at t1");
        // (0.7, -1, 0) is orthogonal to the spatial gradient (1, 0.7, 0.4) of the linear field:
        // the point stays on f = alpha at t1.
        const auto* g = std::get_if<RegularGrid>(s.volume->context.grid.get());
        const double d = 2.0 * g->spacing[0] / std::sqrt(0.49 + 1.0);
        s.mesh.points[v][0] += 0.7 * d;
        s.mesh.points[v][1] -= d;
      });
  // Boundary pieces (the surfaces at t1, from extract_boundary_pieces, mutated).
  auto add_pieces = [&](std::string name, std::string what, auto f) {
    m.push_back({std::move(name), T::boundary, MutationInput::volume, "linear", std::move(what),
                 [f](const Subject& c, std::uint64_t seed) {
                   Subject s = c;
                   const BoundaryClassifier cls(s.volume->context.grid, 0, 1, s.volume->alpha, s.volume->beta);
                   s.pieces = extract_boundary_pieces(s.mesh, cls);
                   f(*s.pieces, seed);
                   return s;
                 }});
  };
  // Triangles of an alpha surface that are not on the grid boundary (some point strictly inside
  // the unit box on every axis it could lie on).
  auto inner_triangles = [](const TriMesh3& s) {
    std::vector<std::size_t> out;
    for (std::size_t k = 0; k < s.triangles.size(); ++k) {
      bool on_box = false;
      for (int a = 0; a < 3; ++a)
        for (double side : {0.0, 1.0}) {
          bool all = true;
          for (auto v : s.triangles[k]) all = all && s.points[v][a] == side;
          on_box = on_box || all;
        }
      if (!on_box) out.push_back(k);
    }
    return out;
  };
  add_pieces("boundary.alpha-facet-dropped", "one triangle dropped from the alpha surface at t1",
             [inner_triangles](BoundaryPieces& p, std::uint64_t seed) {
               auto& tri = p.surface_alpha_start.triangles;
               tri.erase(tri.begin() + std::ptrdiff_t(pick(inner_triangles(p.surface_alpha_start), seed, 31, "an alpha triangle")));
             });
  add_pieces("boundary.facet-alpha-to-beta", "one triangle moved from the alpha to the beta surface at t1",
             [inner_triangles](BoundaryPieces& p, std::uint64_t seed) {
               TriMesh3& a = p.surface_alpha_start;
               TriMesh3& b = p.surface_beta_start;
               const std::size_t k = pick(inner_triangles(a), seed, 32, "an alpha triangle");
               std::array<std::uint32_t, 3> moved;
               for (int i = 0; i < 3; ++i) {
                 const auto v = a.triangles[k][i];
                 moved[i] = static_cast<std::uint32_t>(b.points.size());
                 b.points.push_back(a.points[v]);
                 b.t.push_back(a.t[v]);
                 if (!b.f.empty()) b.f.push_back(a.f[v]);
               }
               b.triangles.push_back(moved);
               a.triangles.erase(a.triangles.begin() + std::ptrdiff_t(k));
             });
  add_pieces("boundary.grid-face-on-alpha",
             "a boundary triangle of the t1 slice lying on the grid boundary added to the alpha surface",
             [](BoundaryPieces& p, std::uint64_t seed) {
               const TetMesh3& vol = p.volume_start;
               std::map<std::array<std::uint32_t, 3>, int> uses;
               for (const auto& t : vol.tets)
                 for (int o = 0; o < 4; ++o) {
                   std::array<std::uint32_t, 3> f;
                   for (int i = 0, n = 0; i < 4; ++i)
                     if (i != o) f[n++] = t[i];
                   std::sort(f.begin(), f.end());
                   ++uses[f];
                 }
               std::vector<std::array<std::uint32_t, 3>> cands;
               for (const auto& [f, u] : uses) {
                 if (u != 1) continue;
                 for (int a = 0; a < 3; ++a)
                   for (double side : {0.0, 1.0}) {
                     bool all = true;
                     for (auto v : f) all = all && vol.points[v][a] == side;
                     if (all) cands.push_back(f);
                   }
               }
               const auto f = pick(cands, seed, 33, "a grid-boundary triangle");
               TriMesh3& a = p.surface_alpha_start;
               std::array<std::uint32_t, 3> added;
               for (int i = 0; i < 3; ++i) {
                 added[i] = static_cast<std::uint32_t>(a.points.size());
                 a.points.push_back(vol.points[f[i]]);
                 a.t.push_back(vol.t.empty() ? 0.0 : vol.t[f[i]]);
                 if (!a.f.empty()) a.f.push_back(vol.f.empty() ? 0.0 : vol.f[f[i]]);
               }
               a.triangles.push_back(added);
             });
  add("boundary.vertex-level-flipped", T::boundary, "linear",
      "an alpha crossing at t1 relabelled as a beta crossing (key level and value)",
      [](Subject& s, std::uint64_t seed) {
        const std::uint32_t v = pick(alpha_crossings_at(s, 0), seed, 34, "a crossing at t1");
        s.mesh.keys[v].level = 1;
        s.mesh.values[v] = s.volume->beta;
      });
  return m;
}

// --- The projection ----------------------------------------------------------------------------

bool fully_inside(const Subject& s, std::uint64_t cell) {
  for (const ConstantCell& c : s.fixtures->constant_cells)
    if (c.cell == cell) return true;
  return false;
}

// Simplices of a class (tet_class code), in fully inside cells or not, with their Radon point
// (the tets' common point beyond the 4D points).
struct ProjectedSimplex {
  std::uint32_t simplex;
  std::uint32_t radon;
  std::vector<std::size_t> tets;
};
std::vector<ProjectedSimplex> projected(const Subject& s, int cls, bool inside) {
  std::map<std::uint32_t, ProjectedSimplex> by;
  const std::size_t n4 = s.mesh.points.size();
  for (std::size_t k = 0; k < s.tets.tets.size(); ++k) {
    if (s.tets.tet_class[k] != cls) continue;
    const std::uint32_t src = s.tets.tet_source[k];
    if (fully_inside(s, s.mesh.simplex_cell[src]) != inside) continue;
    auto& p = by[src];
    p.simplex = src;
    p.tets.push_back(k);
    for (auto v : s.tets.tets[k])
      if (v >= n4) p.radon = v;
  }
  std::vector<ProjectedSimplex> out;
  for (auto& [k, p] : by) out.push_back(p);
  return out;
}

std::vector<Mutation> projection_mutations() {
  using T = MutationStage;
  std::vector<Mutation> m;
  auto add = [&](std::string name, std::string what, auto f) {
    m.push_back({std::move(name), T::projection, MutationInput::projection, "linear", std::move(what),
                 [f](const Subject& c, std::uint64_t seed) {
                   Subject s = c;
                   f(s, seed);
                   return s;
                 }});
  };
  add("projection.radon-moved", "R of one class 1 simplex (in a crossed cell) moved 30 % towards a vertex",
      [](Subject& s, std::uint64_t seed) {
        const auto p = pick(projected(s, 1, false), seed, 41, "a class 1 simplex");
        const auto q = s.fixtures->frame.project(s.mesh.points[s.mesh.simplices[p.simplex][0]]);
        auto& r = s.tets.points[p.radon];
        for (int c = 0; c < 3; ++c) r[c] += 0.3 * (q[c] - r[c]);
      });
  add("projection.dt-sign-flipped", "dt at R of one simplex in a fully inside cell negated",
      [](Subject& s, std::uint64_t seed) {
        const auto p = pick(projected(s, 1, true), seed, 42, "a class 1 simplex inside");
        s.tets.dt[p.radon] = -s.tets.dt[p.radon];
      });
  add("projection.dt-scaled", "dt at R of one simplex in a crossed cell scaled by 1.001",
      [](Subject& s, std::uint64_t seed) {
        const auto p = pick(projected(s, 1, false), seed, 43, "a class 1 simplex");
        s.tets.dt[p.radon] *= 1.001;
      });
  auto erase_tet = [](ThickTetMesh& t, std::size_t k) {
    t.tets.erase(t.tets.begin() + std::ptrdiff_t(k));
    t.tet_class.erase(t.tet_class.begin() + std::ptrdiff_t(k));
    t.tet_source.erase(t.tet_source.begin() + std::ptrdiff_t(k));
  };
  add("projection.tet-dropped", "one tetrahedron of a simplex in a fully inside cell dropped",
      [erase_tet](Subject& s, std::uint64_t seed) {
        const auto p = pick(projected(s, 1, true), seed, 44, "a class 1 simplex inside");
        erase_tet(s.tets, p.tets[mix(seed, 45) % p.tets.size()]);
      });
  add("projection.tet-duplicated", "one tetrahedron of a simplex in a crossed cell listed twice",
      [](Subject& s, std::uint64_t seed) {
        const auto p = pick(projected(s, 1, false), seed, 46, "a class 1 simplex");
        const std::size_t k = p.tets[mix(seed, 47) % p.tets.size()];
        s.tets.tets.push_back(s.tets.tets[k]);
        s.tets.tet_class.push_back(s.tets.tet_class[k]);
        s.tets.tet_source.push_back(s.tets.tet_source[k]);
      });
  add("projection.class-swapped",
      "one class 1 simplex (fully inside cell) decomposed as class 2 (a sign of its Radon partition flipped)",
      [](Subject& s, std::uint64_t seed) {
        const auto p = pick(projected(s, 1, true), seed, 48, "a class 1 simplex inside");
        ProjectOptions po;
        po.spatial_node_count = static_cast<std::uint64_t>(nodes_of(s));
        po.parallel = false;
        auto proj = classify_simplices(s.mesh, po);
        auto& sp = proj[p.simplex];
        for (auto& sg : sp.sign) {  // flip one member of the two-point side
          int same = 0;
          for (auto o : sp.sign) same += o == sg;
          if (sg != 0 && same == 2) {
            sg = static_cast<std::int8_t>(-sg);
            break;
          }
        }
        sp.cls = projection_class_from_signs(sp.sign);
        s.tets = decompose_simplices(s.mesh, s.fixtures->frame, proj, Decomposition::table2, false);
      });
  add("projection.table1", "the whole volume decomposed by Table 1 (no R; dt = 1 at every vertex)",
      [](Subject& s, std::uint64_t) {
        ProjectOptions po;
        po.spatial_node_count = static_cast<std::uint64_t>(nodes_of(s));
        po.decomposition = Decomposition::table1;
        po.parallel = false;
        s.tets = project_simplices(s.mesh, po);
      });
  add("projection.t-changed", "t at one projected 4D point shifted by a quarter of the time step",
      [](Subject& s, std::uint64_t seed) {
        s.tets.t[mix(seed, 49) % s.mesh.points.size()] += 0.25;
      });
  add("projection.dt-nan", "dt at R of one simplex set to NaN", [](Subject& s, std::uint64_t seed) {
    const auto p = pick(projected(s, 1, false), seed, 50, "a class 1 simplex");
    s.tets.dt[p.radon] = std::nan("");
  });
  return m;
}

// --- Rendered images -----------------------------------------------------------------------------

std::vector<Mutation> image_mutations() {
  using T = MutationStage;
  std::vector<Mutation> m;
  auto add = [&](std::string name, std::string what, auto f) {
    m.push_back({std::move(name), T::image, MutationInput::image, "linear", std::move(what),
                 [f](const Subject& c, std::uint64_t seed) {
                   Subject s = c;
                   f(s, seed);
                   return s;
                 }});
  };
  add("image.tet-missing", "the PT image rendered with one tetrahedron (of the thickest 1 %) left out",
      [](Subject& s, std::uint64_t seed) {
        ThickTetMesh t = s.tets;
        std::vector<std::pair<double, std::size_t>> by_dt;  // max dt of a tet's vertices
        for (std::size_t k = 0; k < t.tets.size(); ++k) {
          double d = 0;
          for (auto v : t.tets[k]) d = std::max(d, t.dt[v]);
          by_dt.emplace_back(-d, k);
        }
        std::sort(by_dt.begin(), by_dt.end());
        const std::size_t top = std::max<std::size_t>(1, by_dt.size() / 100);
        const std::size_t k = by_dt[mix(seed, 61) % top].second;
        t.tets.erase(t.tets.begin() + std::ptrdiff_t(k));
        t.tet_class.erase(t.tet_class.begin() + std::ptrdiff_t(k));
        t.tet_source.erase(t.tet_source.begin() + std::ptrdiff_t(k));
        s.image = render_volume(*s.fixtures, t, s.fixtures->tau, false);
      });
  add("image.opacity-scaled", "the PT image rendered with the extinction scaled by 1.05",
      [](Subject& s, std::uint64_t) { s.image = render_volume(*s.fixtures, s.tets, 1.05 * s.fixtures->tau, false); });
  add("image.pixel-nudged", "one covered pixel's optical depths raised by 1e-4 (below PT's accuracy)",
      [](Subject& s, std::uint64_t seed) {
        std::vector<std::size_t> covered;
        for (std::size_t i = 0; i < s.image.pixel_count(); ++i)
          if (s.image.data[i * 4 + 3] > 0.1f) covered.push_back(i);
        const std::size_t i = pick(covered, seed, 62, "a covered pixel");
        for (int c = 0; c < 4; ++c) s.image.data[i * 4 + c] += 1e-4f;
      });
  return m;
}

}  // namespace

const std::vector<Mutation>& mutation_catalog() {
  static const std::vector<Mutation> all = [] {
    std::vector<Mutation> out;
    for (auto part : {table_mutations(), volume_mutations(), projection_mutations(), image_mutations()})
      out.insert(out.end(), part.begin(), part.end());
    return out;
  }();
  return all;
}

const Mutation* find_mutation(const std::string& name) {
  for (const Mutation& m : mutation_catalog())
    if (m.name == name) return &m;
  return nullptr;
}

}  // namespace tviv
