// The convex-hull construction of table entries (see table_generation.hpp), independent of the
// kernel: hull inputs, labels, the iso-vertex naming, orientation and canonical form.
#include "tviv/geometry/table_generation.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "table/hull.hpp"
#include "tviv/core/error.hpp"

namespace tviv {

const char* to_string(TableKernel kernel) {
  switch (kernel) {
    case TableKernel::filtered_exact: return "epick";
    case TableKernel::exact: return "epeck";
    case TableKernel::naive_double: return "naive";
  }
  return "?";
}

const char* to_string(TableType type) {
  return type == TableType::isosurface ? "isosurface" : "interval";
}

const char* to_string(TableOrientation orientation) {
  switch (orientation) {
    case TableOrientation::positive: return "positive";
    case TableOrientation::negative: return "negative";
    case TableOrientation::unoriented: return "unoriented";
    case TableOrientation::undeclared: return "undeclared";
  }
  return "?";
}

void reverse_orientation(LookupTable& table) {
  for (TableEntry& e : table.entries) {
    const std::size_t k = static_cast<std::size_t>(e.simplex_dim) + 1;
    if (k < 2) continue;  // points carry no orientation
    for (std::size_t s = 0; s + k <= e.vertices.size(); s += k)
      std::swap(e.vertices[s + k - 2], e.vertices[s + k - 1]);
  }
  if (table.orientation == TableOrientation::negative) table.orientation = TableOrientation::positive;
  else if (table.orientation != TableOrientation::unoriented) table.orientation = TableOrientation::negative;
}

TableKernel table_kernel_from_string(const std::string& name) {
  if (name == "epick" || name == "filtered" || name == "filtered_exact")
    return TableKernel::filtered_exact;
  if (name == "epeck" || name == "exact") return TableKernel::exact;
  if (name == "naive" || name == "naive_double" || name == "double")
    return TableKernel::naive_double;
  throw InputError("", "--kernel", "unknown table kernel '" + name +
                                     "' (expected filtered, exact or naive; epick and epeck are "
                                     "CGAL's names for the first two)");
}

std::uint64_t case_count(const Polytope& polytope, TableType type) {
  std::uint64_t n = 1;
  const std::uint64_t base = type == TableType::isosurface ? 2 : 3;
  for (int v = 0; v < polytope.vertex_count(); ++v) {
    if (n > (std::uint64_t{1} << 62) / base)
      throw InputError("", "", "table of a polytope with " +
                                   std::to_string(polytope.vertex_count()) +
                                   " vertices has too many cases");
    n *= base;
  }
  return n;
}

int iso_vertex_count(const Polytope& polytope, TableType type) {
  return type == TableType::isosurface ? polytope.edge_count()
                                       : 2 * polytope.edge_count() + polytope.vertex_count();
}

std::vector<std::vector<int>> iso_vertex_midpoints(const Polytope& p, TableType type) {
  std::vector<std::vector<int>> pos;
  auto midpoint = [&](int e) {
    std::vector<int> c(p.dim);
    for (int j = 0; j < p.dim; ++j)
      c[j] = p.vertices[p.edges[e][0]][j] + (p.vertices[p.edges[e][1]][j] - p.vertices[p.edges[e][0]][j]) / 2;
    return c;
  };
  if (type == TableType::isosurface) {
    for (int e = 0; e < p.edge_count(); ++e) pos.push_back(midpoint(e));
  } else {
    for (int e = 0; e < p.edge_count(); ++e) {
      pos.push_back(midpoint(e));
      pos.push_back(midpoint(e));
    }
    for (const auto& v : p.vertices) pos.push_back(v);
  }
  return pos;
}

std::vector<int> case_digits(const Polytope& p, TableType type, std::uint64_t code) {
  const std::uint64_t base = type == TableType::isosurface ? 2 : 3;
  std::vector<int> d(p.vertex_count());
  for (auto& x : d) {
    x = static_cast<int>(code % base);
    code /= base;
  }
  return d;
}

std::uint64_t case_code_of(const std::vector<int>& digits, TableType type) {
  const std::uint64_t base = type == TableType::isosurface ? 2 : 3;
  std::uint64_t code = 0;
  for (std::size_t i = digits.size(); i-- > 0;) code = code * base + digits[i];
  return code;
}

namespace {

// Sorts each simplex's codes (keeping orientation: an odd sort swaps the last two) and the
// simplices, so that equal triangulations are equal entries.
void canonicalize(TableEntry& e) {
  const int k = e.simplex_dim + 1;
  const std::size_t n = e.simplex_count();
  std::vector<std::vector<IsoVertexCode>> simplices(n);
  for (std::size_t s = 0; s < n; ++s) {
    std::vector<IsoVertexCode> c(e.vertices.begin() + s * k, e.vertices.begin() + (s + 1) * k);
    bool odd = false;  // insertion sort, counting swaps
    for (int i = 1; i < k; ++i)
      for (int j = i; j > 0 && c[j - 1] > c[j]; --j) {
        std::swap(c[j - 1], c[j]);
        odd = !odd;
      }
    if (odd && k >= 2) std::swap(c[k - 2], c[k - 1]);
    simplices[s] = std::move(c);
  }
  std::sort(simplices.begin(), simplices.end());
  e.vertices.clear();
  for (const auto& c : simplices) e.vertices.insert(e.vertices.end(), c.begin(), c.end());
}

using HullFn = void (*)(int, const std::vector<int>&, int, const std::vector<std::uint64_t>&,
                        std::vector<int>&);

HullFn hull_function(TableKernel kernel) {
  switch (kernel) {
    case TableKernel::filtered_exact: return &detail::hull_boundary_facets<HullFilteredExactKernel>;
    case TableKernel::exact: return &detail::hull_boundary_facets<HullExactKernel>;
    case TableKernel::naive_double: return &detail::hull_boundary_facets<HullNaiveDoubleKernel>;
  }
  throw std::logic_error("unknown table kernel");
}

}  // namespace

struct EntryGenerator::Impl {
  Polytope polytope;  // the cell
  TableType type;
  TableKernel kernel;
  HullFn hull;
  Polytope q;  // the polytope the hull is taken in: the cell, or cell x [0, 1]
  int cell_vertices = 0, cell_edges = 0;
  // Hull candidates of q (every vertex and edge midpoint) in colex order.
  struct Candidate {
    bool is_edge;
    int index;
    std::vector<int> coords;
    std::uint64_t facet_mask;
  };
  std::vector<Candidate> candidates;
  std::vector<IsoVertexCode> edge_code;  // q edge -> output iso-vertex code
  std::uint64_t cases = 0;

  Impl(const Polytope& p, TableType t, TableKernel k)
      : polytope(p), type(t), kernel(k), hull(hull_function(k)) {
    q = t == TableType::isosurface ? p : make_prism(p);
    cell_vertices = p.vertex_count();
    cell_edges = p.edge_count();
    cases = tviv::case_count(p, t);
    if (q.vertex_count() > 64 || q.facets.size() > 64)
      throw InputError("", "", "table polytope too large (more than 64 vertices or facets)");
    if (iso_vertex_count(p, t) > 256)
      throw InputError("", "", "table polytope has more than 256 iso-vertices");
    std::vector<std::uint64_t> vmask(q.vertex_count(), 0);
    for (std::size_t f = 0; f < q.facets.size(); ++f)
      for (int v : q.facets[f]) vmask[v] |= std::uint64_t{1} << f;
    for (int v = 0; v < q.vertex_count(); ++v)
      candidates.push_back({false, v, q.vertices[v], vmask[v]});
    for (int e = 0; e < q.edge_count(); ++e) {
      std::vector<int> c(q.dim);
      const auto& a = q.vertices[q.edges[e][0]];
      const auto& b = q.vertices[q.edges[e][1]];
      for (int j = 0; j < q.dim; ++j) c[j] = a[j] + (b[j] - a[j]) / 2;  // no overflow near INT_MAX
      candidates.push_back({true, e, c, vmask[q.edges[e][0]] & vmask[q.edges[e][1]]});
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& x, const Candidate& y) {
                       return std::lexicographical_compare(x.coords.rbegin(), x.coords.rend(),
                                                           y.coords.rbegin(), y.coords.rend());
                     });
    edge_code.resize(q.edge_count());
    for (int e = 0; e < q.edge_count(); ++e) {
      if (t == TableType::isosurface) {
        edge_code[e] = static_cast<IsoVertexCode>(e);
      } else if (e < cell_edges) {
        edge_code[e] = static_cast<IsoVertexCode>(2 * e);
      } else if (e < 2 * cell_edges) {
        edge_code[e] = static_cast<IsoVertexCode>(2 * (e - cell_edges) + 1);
      } else {
        edge_code[e] = static_cast<IsoVertexCode>(2 * cell_edges + (e - 2 * cell_edges));
      }
    }
  }

  TableEntry generate(std::uint64_t code) const {
    if (code >= cases)
      throw InputError("", "", "case code " + std::to_string(code) + " out of range (table has " +
                                   std::to_string(cases) + " cases)");
    // Labels of q's vertices.
    std::uint64_t plus = 0;
    if (type == TableType::isosurface) {
      plus = code;
    } else {
      std::uint64_t c = code;
      for (int v = 0; v < cell_vertices; ++v) {
        const int d = static_cast<int>(c % 3);
        c /= 3;
        if (d >= 1) plus |= std::uint64_t{1} << v;
        if (d == 2) plus |= std::uint64_t{1} << (v + cell_vertices);
      }
    }
    TableEntry entry;
    entry.simplex_dim = type == TableType::isosurface ? polytope.dim - 1 : polytope.dim;
    const std::uint64_t all = q.vertex_count() == 64 ? ~std::uint64_t{0}
                                                      : (std::uint64_t{1} << q.vertex_count()) - 1;
    if (plus == 0 || plus == all) return entry;  // no isosurface
    auto is_plus = [&](int v) { return (plus >> v) & 1; };
    thread_local std::vector<int> coords;
    thread_local std::vector<std::uint64_t> masks;
    thread_local std::vector<int> which;  // candidate index of each hull point
    thread_local std::vector<int> facets;
    coords.clear();
    masks.clear();
    which.clear();
    for (int ci = 0; ci < static_cast<int>(candidates.size()); ++ci) {
      const Candidate& c = candidates[ci];
      const bool take = c.is_edge ? is_plus(q.edges[c.index][0]) != is_plus(q.edges[c.index][1])
                                  : is_plus(c.index) != 0;
      if (!take) continue;
      coords.insert(coords.end(), c.coords.begin(), c.coords.end());
      masks.push_back(c.facet_mask);
      which.push_back(ci);
    }
    try {
      hull(q.dim, coords, static_cast<int>(which.size()), masks, facets);
    } catch (const std::logic_error& e) {  // name the case (hull_impl.hpp knows only points)
      throw std::logic_error(std::string(e.what()) + ", case " + std::to_string(code) + " of the " +
                             std::to_string(polytope.dim) + "D " + polytope.name + " " +
                             to_string(type) + " table");
    }
    const int k = q.dim;  // points per hull facet
    entry.vertices.reserve(facets.size());
    for (std::size_t f = 0; f < facets.size(); f += k) {
      for (int i = 0; i < k; ++i) {
        const Candidate& c = candidates[which[facets[f + i]]];
        if (!c.is_edge)
          throw std::runtime_error(std::string("tviv tables (") + to_string(kernel) +
                                   "): an isosurface facet through a polytope vertex, case " +
                                   std::to_string(code));
        entry.vertices.push_back(edge_code[c.index]);
      }
      // Interval simplices: the lifted orientation has its normal toward the + side (low w), so
      // the projected determinant is <= 0; one swap makes it >= 0 (see the header).
      if (type == TableType::interval)
        std::swap(entry.vertices[entry.vertices.size() - 1], entry.vertices[entry.vertices.size() - 2]);
    }
    canonicalize(entry);
    return entry;
  }
};

EntryGenerator::EntryGenerator(const Polytope& polytope, TableType type, TableKernel kernel)
    : impl_(std::make_unique<Impl>(polytope, type, kernel)) {}
EntryGenerator::~EntryGenerator() = default;
EntryGenerator::EntryGenerator(EntryGenerator&&) noexcept = default;
EntryGenerator& EntryGenerator::operator=(EntryGenerator&&) noexcept = default;
const Polytope& EntryGenerator::polytope() const { return impl_->polytope; }
TableType EntryGenerator::type() const { return impl_->type; }
TableKernel EntryGenerator::kernel() const { return impl_->kernel; }
std::uint64_t EntryGenerator::case_count() const { return impl_->cases; }
TableEntry EntryGenerator::generate(std::uint64_t code) const { return impl_->generate(code); }

template <class KernelTag>
TableEntry generate_entry(const Polytope& polytope, TableType type, std::uint64_t code) {
  return EntryGenerator(polytope, type, KernelTag::id).generate(code);
}
template TableEntry generate_entry<HullFilteredExactKernel>(const Polytope&, TableType, std::uint64_t);
template TableEntry generate_entry<HullExactKernel>(const Polytope&, TableType, std::uint64_t);
template TableEntry generate_entry<HullNaiveDoubleKernel>(const Polytope&, TableType, std::uint64_t);

LookupTable generate_table(const Polytope& polytope, TableType type, TableKernel kernel) {
  EntryGenerator gen(polytope, type, kernel);
  if (gen.case_count() > (std::uint64_t{1} << 24))
    throw InputError("", "", "table with " + std::to_string(gen.case_count()) +
                                 " cases is too large to generate whole (use the lazy table)");
  LookupTable table;
  table.type = type;
  table.polytope = polytope;
  table.generator = std::string("tviv convex hull, CGAL ") + to_string(kernel);
  table.entries.resize(gen.case_count());
  tbb::parallel_for(tbb::blocked_range<std::uint64_t>(0, gen.case_count(), 16),
                    [&](const tbb::blocked_range<std::uint64_t>& r) {
                      for (auto c = r.begin(); c != r.end(); ++c) table.entries[c] = gen.generate(c);
                    });
  return table;
}

std::size_t entry_bytes(const TableEntry& entry) {
  return sizeof(TableEntry) + entry.vertices.capacity() * sizeof(IsoVertexCode);
}

namespace {
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void byte(std::uint8_t b) {
    h ^= b;
    h *= 1099511628211ull;
  }
  void u64(std::uint64_t x) {
    for (int i = 0; i < 8; ++i) byte(static_cast<std::uint8_t>(x >> (8 * i)));
  }
};
}  // namespace

std::uint64_t table_checksum(const LookupTable& t) {
  Fnv f;
  f.byte(static_cast<std::uint8_t>(t.type));
  for (char ch : t.polytope.name) f.byte(static_cast<std::uint8_t>(ch));
  f.u64(static_cast<std::uint64_t>(t.polytope.dim));
  for (const auto& v : t.polytope.vertices)
    for (int x : v) f.u64(static_cast<std::uint64_t>(x));
  for (const auto& e : t.polytope.edges) {
    f.u64(static_cast<std::uint64_t>(e[0]));
    f.u64(static_cast<std::uint64_t>(e[1]));
  }
  f.u64(t.entries.size());
  for (std::size_t i = 0; i < t.entries.size(); ++i) {
    f.u64(t.code_of(i));
    f.u64(static_cast<std::uint64_t>(t.entries[i].simplex_dim));
    f.u64(t.entries[i].vertices.size());
    for (auto c : t.entries[i].vertices) f.byte(c);
  }
  return f.h;
}

}  // namespace tviv
