// The facet certificate (consistency_stream.hpp): the facet check's counts from the table
// entries the cells claim to be, without sorting the volume's facets.
//
// What a pass proves, and why it gives check_facets' counts:
//  1. Every cell's simplices are exactly the simplices of its table entry (case code recomputed
//     from the step values) on its vertex keys, all with the entry's orientation or all with the
//     opposite one, and no two points of a pair share a key. So the volume is the table applied
//     to the data, vertex for vertex.
//  2. Every entry used pairs its own facets inside the cell (twice, opposite orientation) or
//     leaves each on one 3-face of the cell or on none (analysed once per distinct case). The
//     table's simplices are not flat at the table's own vertex positions, so a facet lies on at
//     most one 3-face and two cells can share it only across a common 3-face.
//  3. For every two cells with a common 3-face (in space; in time, the same cell in consecutive
//     pairs) the two entries restricted to that face are the same facets with opposite
//     orientation: decided once per distinct (case, case, face correspondence, relative cell
//     sign) and counted for the rest.
//  4. Facets used once (on no face, or on a face without a neighbour: grid boundary, first or
//     last step) are classified one by one by the BoundaryClassifier, as check_facets does.
// Every facet of the volume is in exactly one of these groups, so the counts are check_facets'.
//
// Determinism: cells and faces are processed in chunks of a fixed size, chunk results merged in
// chunk order; the worst offender is the highest rank, then the smallest space-time cell, then
// the smallest simplex. Caches only hold pure functions of their keys.
#include "facet_certificate.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "orientation_certified.hpp"
#include "tviv/geometry/extract.hpp"

namespace tviv::detail {

namespace {

constexpr std::int64_t kChunk = 2048;  // cells (or faces) per task; fixed: output ignores threads

// Offence ranks: the worst offender is the highest rank.
enum Rank : int { kNone = 0, kSameOrientation = 1, kCrack = 2, kEntryFault = 3, kNotTheEntry = 4 };

struct Offence {
  int rank = kNone;
  std::int64_t cell = -1, simplex = -1;
  std::string what;
  // Whether an offence (r, c, s) is worse than this one.
  bool beaten_by(int r, std::int64_t c, std::int64_t s) const {
    if (r != rank) return r > rank;
    if (c != cell) return c < cell;
    return s < simplex;
  }
};

struct Tally {
  FacetCounts n;
  std::uint64_t failures = 0;
  Offence worst;
  // On a tie in (rank, cell, simplex) (one cell's two cracked faces) the smaller text wins, so
  // the worst does not depend on the order offences are tallied in (which faces were cached:
  // a block of pairs checked on its own rank starts with an empty cache).
  template <class What>
  void offend(int rank, std::int64_t cell, std::int64_t simplex, const What& what) {
    ++failures;
    if (worst.beaten_by(rank, cell, simplex)) worst = {rank, cell, simplex, what()};
    else if (worst.rank == rank && worst.cell == cell && worst.simplex == simplex)
      worst.what = std::min(worst.what, std::string(what()));
  }
  void merge_worst(const Offence& o) {
    if (o.rank == kNone) return;
    if (worst.beaten_by(o.rank, o.cell, o.simplex)) worst = o;
    else if (worst.rank == o.rank && worst.cell == o.cell && worst.simplex == o.simplex)
      worst.what = std::min(worst.what, o.what);
  }
  void merge(const Tally& o) {
    n += o.n;
    failures += o.failures;
    merge_worst(o.worst);
  }
};

// Sorts five (or four) codes ascending; returns +1 for an even permutation, -1 for odd.
template <std::size_t N>
int sort_with_parity(std::array<std::uint8_t, N>& c) {
  int parity = 1;
  for (std::size_t a = 0; a < N; ++a)
    for (std::size_t b = 0; b + 1 < N - a; ++b)
      if (c[b] > c[b + 1]) {
        std::swap(c[b], c[b + 1]);
        parity = -parity;
      }
  return parity;
}

// A facet of an entry: its codes ascending, the sign of its induced orientation relative to
// that order, and the entry simplex it belongs to.
struct EntryFacet {
  std::array<std::uint8_t, 4> codes;
  std::int8_t sign;
  std::uint16_t simplex;
  bool has_node = false;  // a vertex at a grid node (its boundary kinds depend on the data)
  // The codes as one number that orders as the array does (cheaper to compare).
  std::uint32_t packed() const {
    return std::uint32_t{codes[0]} << 24 | std::uint32_t{codes[1]} << 16 |
           std::uint32_t{codes[2]} << 8 | codes[3];
  }
};

// What the certificate needs to know about one table entry (a pure function of the case).
struct EntryInfo {
  std::vector<std::array<std::uint8_t, 5>> listed;  // per simplex, codes as the entry lists them
  std::vector<std::uint8_t> codes;                  // distinct codes used
  std::uint64_t internal_pairs = 0;                 // facets shared inside the cell
  std::vector<EntryFacet> loose;                    // used once, on no 3-face of the cell
  std::vector<std::vector<EntryFacet>> on_facet;    // per polytope facet, by codes
  std::string fault;                                // the entry's own facets are inconsistent
  // Structured grids: per simplex as listed, its orientation at the table's vertex positions
  // (index space, doubled; the same in every cell), before the grid's handedness: what the
  // orientation check would compute for each simplex of a cell that matches this entry.
  std::vector<std::int8_t> table_sign;
  // The BoundaryClassifier's kinds of each facet used once without a node vertex (loose ones
  // first, then by polytope facet from facet_offset), filled on first use: for these they
  // depend only on the entry (a loose facet lies on no time step or grid face, a facet on an
  // open face always on the same one), so one call stands for every cell with this case.
  std::unique_ptr<std::atomic<std::uint32_t>[]> kinds;
  std::vector<std::size_t> facet_offset;
  static constexpr std::uint32_t kUnknown = ~std::uint32_t{0};
  bool empty() const { return listed.empty(); }
};

// How the vertices of one cell's 3-face meet those of its neighbour's.
struct Correspondence {
  int facet_a = -1, facet_b = -1;
  std::array<std::int8_t, 16> vertex{};  // A's table vertex -> B's (-1 off the face)
  auto key() const { return std::tuple(facet_a, facet_b, vertex); }
};

struct FaceResult {
  std::uint32_t opposite = 0, same = 0, unmatched = 0;
};

// Two spatial cells with a common 3-face, through correspondence `corr`.
struct Adjacency {
  std::int64_t a, b;
  std::uint8_t corr;
};

}  // namespace

struct FacetCertificate::Impl {
  VolumeContext ctx;
  const BoundaryClassifier& classifier;
  const IntervalTable& table;
  const Polytope& poly;
  const Grid& grid;
  CellKind kind;
  int nv = 0, tv = 0, two_e = 0, code_count = 0;
  std::int64_t cells = 0, nodes = 0;
  std::vector<std::uint32_t> code_mask;   // polytope vertices a code lies on
  std::vector<std::uint32_t> facet_mask;  // vertices of each polytope facet
  std::array<std::array<std::int8_t, 16>, 16> edge_index{};
  int time_low = -1, time_high = -1;
  std::vector<Correspondence> corrs;  // [0] is the time correspondence (later face -> earlier)
  std::vector<Adjacency> adjacency;   // spatial, a < b
  std::vector<std::uint32_t> incident_begin, incident;  // per cell, its adjacencies (CSR)
  std::vector<std::uint16_t> open_faces;  // per cell: spatial facets without a neighbour
  // Structured hexahedral grids: cell c = i + cx (j + cy k) has table vertex v at node
  // i + nx (j + ny k) + node_offset[v] (checked for every cell at construction), so a cell's
  // nodes are computed, not stored. Otherwise (tetrahedral grids) table_nodes holds them.
  bool uniform = false;
  std::int64_t cx = 0, cy = 0, cz = 0, nx = 0, ny = 0;
  std::array<std::int64_t, 8> node_offset{};
  std::vector<std::int64_t> table_nodes;  // per cell: its nodes in table vertex order
  int handedness = 1;  // structured grids: the orientation check's frame (grid_handedness)

  std::unordered_map<std::uint64_t, std::unique_ptr<const EntryInfo>> entries;
  std::unordered_map<std::uint64_t, FaceResult> faces;
  // One pair's cells. Every cell has a class (all digits 0, all 2, or crossed); only crossed
  // cells have their code stored, and only cells that were checked (crossed, or named by a
  // simplex) a sign and a busy flag other than the defaults 1 and 0: the per-pair work is in
  // proportion to those, not to the grid.
  enum Class : std::uint8_t { kAllBelow = 0, kAllAbove = 1, kCrossed = 2 };
  struct PairCells {
    std::vector<std::uint8_t> cls;
    std::vector<std::uint64_t> code;
    std::vector<std::int8_t> sign;    // +1 / -1: the entry's orientation or the opposite; 0: differs
    std::vector<std::uint8_t> busy;   // its entry has simplices
    std::vector<std::uint32_t> checked;    // cells whose sign or busy flag was set, ascending
    std::vector<std::uint32_t> busy_list;  // its busy cells, ascending
  };
  PairCells now, prev;  // this pair's cells and the previous pair's (for the faces in step k)
  bool have_prev = false;
  // The interval digits of step digits_step at every node (the next pair's earlier step), and
  // buffers reused from pair to pair.
  std::vector<std::uint8_t> digits, digits_next;
  std::size_t digits_step = ~std::size_t{0};
  std::vector<std::uint16_t> node_bit;
  Tally total;

  Impl(const VolumeContext& c, const BoundaryClassifier& cls, const IntervalTable& t)
      : ctx(c), classifier(cls), table(t), poly(t.polytope()), grid(*c.grid), kind(cell_kind(grid)) {
    nv = cell_vertex_count(kind);
    tv = 2 * nv;
    if (poly.vertex_count() != tv || poly.dim != 4 || tv > 16)
      throw std::logic_error("FacetCertificate: the table's polytope does not match the cells");
    two_e = 2 * poly.edge_count();
    code_count = two_e + tv;
    cells = cell_count(grid);
    nodes = node_count(grid);
    for (auto& row : edge_index) row.fill(-1);
    code_mask.resize(static_cast<std::size_t>(code_count));
    for (int e = 0; e < poly.edge_count(); ++e) {
      const auto [u, w] = poly.edges[static_cast<std::size_t>(e)];
      edge_index[u][w] = edge_index[w][u] = static_cast<std::int8_t>(e);
      code_mask[2 * e] = code_mask[2 * e + 1] = (1u << u) | (1u << w);
    }
    for (int v = 0; v < tv; ++v) code_mask[static_cast<std::size_t>(two_e + v)] = 1u << v;
    for (std::size_t f = 0; f < poly.facets.size(); ++f) {
      std::uint32_t m = 0;
      for (int v : poly.facets[f]) m |= 1u << v;
      facet_mask.push_back(m);
      const std::uint32_t low = (1u << nv) - 1;
      if (m == low) time_low = static_cast<int>(f);
      if (m == low << nv) time_high = static_cast<int>(f);
    }
    Correspondence time;
    time.facet_a = time_high;
    time.facet_b = time_low;
    time.vertex.fill(-1);
    for (int v = 0; v < nv; ++v) time.vertex[static_cast<std::size_t>(v + nv)] = static_cast<std::int8_t>(v);
    corrs.push_back(time);
    build_adjacency();
    incident_begin.assign(static_cast<std::size_t>(cells) + 1, 0);
    for (const Adjacency& a : adjacency) {
      ++incident_begin[static_cast<std::size_t>(a.a) + 1];
      ++incident_begin[static_cast<std::size_t>(a.b) + 1];
    }
    for (std::size_t c = 0; c < static_cast<std::size_t>(cells); ++c) incident_begin[c + 1] += incident_begin[c];
    incident.resize(incident_begin.back());
    {
      std::vector<std::uint32_t> fill(incident_begin.begin(), incident_begin.end() - 1);
      for (std::size_t i = 0; i < adjacency.size(); ++i) {
        incident[fill[static_cast<std::size_t>(adjacency[i].a)]++] = static_cast<std::uint32_t>(i);
        incident[fill[static_cast<std::size_t>(adjacency[i].b)]++] = static_cast<std::uint32_t>(i);
      }
    }
    set_up_nodes();
    if (uniform) handedness = ctx.handedness != 0 ? ctx.handedness : grid_handedness(grid);
    for (PairCells* p : {&now, &prev}) {
      p->cls.assign(static_cast<std::size_t>(cells), kAllBelow);
      p->code.assign(static_cast<std::size_t>(cells), 0);
      p->sign.assign(static_cast<std::size_t>(cells), 1);
      p->busy.assign(static_cast<std::size_t>(cells), 0);
    }
  }

  // Either the uniform node pattern of a structured grid (checked on every cell) or the table.
  void set_up_nodes() {
    if (kind == CellKind::Hexahedron && cells > 0) {
      const Index3 d = grid_dims(grid);
      nx = d[0];
      ny = d[1];
      cx = d[0] - 1;
      cy = d[1] - 1;
      cz = d[2] - 1;
      node_offset = cell_table_nodes(0);
      std::atomic<bool> holds{cx * cy * cz == cells};
      tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, cells, 4096), [&](const auto& r) {
        for (std::int64_t c = r.begin(); c < r.end() && holds.load(std::memory_order_relaxed); ++c) {
          const auto nd = cell_table_nodes(c);
          const std::int64_t b = base_node(c);
          for (int v = 0; v < nv; ++v)
            if (nd[static_cast<std::size_t>(v)] != b + node_offset[static_cast<std::size_t>(v)])
              holds.store(false, std::memory_order_relaxed);
        }
      });
      uniform = holds.load();
      if (uniform) return;
    }
    table_nodes.resize(static_cast<std::size_t>(cells) * static_cast<std::size_t>(nv));
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, cells, 4096), [&](const auto& r) {
      for (std::int64_t c = r.begin(); c < r.end(); ++c) {
        const auto nd = cell_table_nodes(c);
        std::copy(nd.begin(), nd.begin() + nv, table_nodes.begin() + c * nv);
      }
    });
  }

  // Structured grids: the node at the cell's lowest corner.
  std::int64_t base_node(std::int64_t c) const {
    const std::int64_t i = c % cx, j = c / cx % cy, k = c / (cx * cy);
    return i + nx * (j + ny * k);
  }

  // A cell's nodes in table vertex order.
  std::array<std::int64_t, 8> nodes_of(std::int64_t c) const {
    std::array<std::int64_t, 8> nd{};
    if (uniform) {
      const std::int64_t b = base_node(c);
      for (int v = 0; v < nv; ++v) nd[static_cast<std::size_t>(v)] = b + node_offset[static_cast<std::size_t>(v)];
    } else {
      std::copy_n(table_nodes.begin() + c * nv, nv, nd.begin());
    }
    return nd;
  }

  std::array<std::int64_t, 8> cell_table_nodes(std::int64_t c) const {
    std::array<std::int64_t, 8> raw{};
    cell_nodes(grid, c, std::span<std::int64_t>(raw.data(), static_cast<std::size_t>(nv)));
    if (kind == CellKind::Tetrahedron) {
      const auto o = prism_local_order(std::span<const std::int64_t>(raw.data(), 4));
      std::copy(o.begin(), o.end(), raw.begin());
    }
    return raw;
  }

  // Spatial nodes of polytope facet f of a cell (sorted, padded), or nothing for time facets.
  std::array<std::int64_t, 4> facet_nodes(const std::array<std::int64_t, 8>& nd, int f) const {
    std::array<std::int64_t, 4> s;
    s.fill(-1);
    int n = 0;
    for (int v : poly.facets[static_cast<std::size_t>(f)])
      if (v < nv) s[static_cast<std::size_t>(n++)] = nd[static_cast<std::size_t>(v)];
    std::sort(s.begin(), s.begin() + n);
    return s;
  }

  bool spatial_facet(int f) const { return f != time_low && f != time_high; }

  // The correspondence of two cells known to share a spatial 3-face (interned).
  std::optional<std::uint8_t> correspondence(std::int64_t a, std::int64_t b) {
    const auto na = cell_table_nodes(a), nb = cell_table_nodes(b);
    for (int fa = 0; fa < static_cast<int>(poly.facets.size()); ++fa) {
      if (!spatial_facet(fa)) continue;
      const auto sa = facet_nodes(na, fa);
      for (int fb = 0; fb < static_cast<int>(poly.facets.size()); ++fb) {
        if (!spatial_facet(fb) || facet_nodes(nb, fb) != sa) continue;
        Correspondence c;
        c.facet_a = fa;
        c.facet_b = fb;
        c.vertex.fill(-1);
        for (int v : poly.facets[static_cast<std::size_t>(fa)])
          for (int w : poly.facets[static_cast<std::size_t>(fb)])
            if (v / nv == w / nv && na[static_cast<std::size_t>(v % nv)] == nb[static_cast<std::size_t>(w % nv)])
              c.vertex[static_cast<std::size_t>(v)] = static_cast<std::int8_t>(w);
        for (std::size_t i = 0; i < corrs.size(); ++i)
          if (corrs[i].key() == c.key()) return static_cast<std::uint8_t>(i);
        if (corrs.size() >= 255) throw std::logic_error("FacetCertificate: too many face correspondences");
        corrs.push_back(c);
        return static_cast<std::uint8_t>(corrs.size() - 1);
      }
    }
    return std::nullopt;
  }

  // Which cells share a spatial 3-face. Structured grids: the neighbour along each axis, one
  // correspondence per axis (cell vertex order is the same in every cell). Tetrahedral grids:
  // tetrahedra sharing a triangle.
  void build_adjacency() {
    open_faces.assign(static_cast<std::size_t>(cells), 0);
    std::uint16_t spatial = 0;
    for (int f = 0; f < static_cast<int>(poly.facets.size()); ++f)
      if (spatial_facet(f)) spatial |= static_cast<std::uint16_t>(1u << f);
    if (kind == CellKind::Hexahedron) {
      const Index3 d = grid_dims(grid);
      const std::int64_t cd[3] = {d[0] - 1, d[1] - 1, d[2] - 1};
      const std::int64_t stride[3] = {1, cd[0], cd[0] * cd[1]};
      for (std::int64_t c = 0; c < cells; ++c) open_faces[static_cast<std::size_t>(c)] = spatial;
      for (int a = 0; a < 3; ++a) {
        if (cd[a] < 2) continue;
        const auto corr = correspondence(0, stride[a]);
        if (!corr) throw std::logic_error("FacetCertificate: neighbouring cells share no face");
        const Correspondence& cc = corrs[*corr];
        for (std::int64_t c = 0; c < cells; ++c) {
          const std::int64_t i = c / stride[a] % cd[a];
          if (i + 1 < cd[a]) {
            adjacency.push_back({c, c + stride[a], *corr});
            open_faces[static_cast<std::size_t>(c)] &= static_cast<std::uint16_t>(~(1u << cc.facet_a));
            open_faces[static_cast<std::size_t>(c + stride[a])] &=
                static_cast<std::uint16_t>(~(1u << cc.facet_b));
          }
        }
      }
      std::sort(adjacency.begin(), adjacency.end(),
                [](const Adjacency& x, const Adjacency& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
      return;
    }
    struct Rec {
      std::array<std::int64_t, 4> nodes;
      std::int64_t cell;
      int facet;
    };
    std::vector<Rec> recs;
    recs.reserve(static_cast<std::size_t>(cells) * 4);
    for (std::int64_t c = 0; c < cells; ++c) {
      const auto nd = cell_table_nodes(c);
      for (int f = 0; f < static_cast<int>(poly.facets.size()); ++f)
        if (spatial_facet(f)) recs.push_back({facet_nodes(nd, f), c, f});
      open_faces[static_cast<std::size_t>(c)] = spatial;
    }
    std::sort(recs.begin(), recs.end(), [](const Rec& x, const Rec& y) {
      return std::tie(x.nodes, x.cell, x.facet) < std::tie(y.nodes, y.cell, y.facet);
    });
    for (std::size_t i = 0; i < recs.size();) {
      std::size_t j = i + 1;
      while (j < recs.size() && recs[j].nodes == recs[i].nodes) ++j;
      if (j - i == 2) {  // a triangle of three or more tetrahedra stays open: classified per facet
        const auto corr = correspondence(recs[i].cell, recs[i + 1].cell);
        if (corr) {
          adjacency.push_back({recs[i].cell, recs[i + 1].cell, *corr});
          open_faces[static_cast<std::size_t>(recs[i].cell)] &= static_cast<std::uint16_t>(~(1u << recs[i].facet));
          open_faces[static_cast<std::size_t>(recs[i + 1].cell)] &=
              static_cast<std::uint16_t>(~(1u << recs[i + 1].facet));
        }
      }
      i = j;
    }
    std::sort(adjacency.begin(), adjacency.end(),
              [](const Adjacency& x, const Adjacency& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
  }

  int facet_of(std::uint32_t mask) const {
    for (std::size_t f = 0; f < facet_mask.size(); ++f)
      if ((mask & ~facet_mask[f]) == 0) return static_cast<int>(f);
    return -1;
  }

  std::unique_ptr<EntryInfo> analyse(std::uint64_t code) const {
    auto info = std::make_unique<EntryInfo>();
    info->on_facet.resize(poly.facets.size());
    if (is_trivial_case(code, tv)) return info;
    const auto entry = table.entry(code);
    if (!entry || entry->vertices.empty()) return info;
    if (entry->simplex_dim != 4 || entry->vertices.size() % 5 != 0) {
      info->fault = "table entry of case " + std::to_string(code) + " is not made of 4-simplices";
      return info;
    }
    const std::size_t n = entry->vertices.size() / 5;
    std::vector<EntryFacet> facets;
    facets.reserve(n * 5);
    std::array<bool, 256> used{};
    for (std::size_t s = 0; s < n; ++s) {
      std::array<std::uint8_t, 5> c;
      for (int q = 0; q < 5; ++q) {
        c[static_cast<std::size_t>(q)] = entry->vertices[s * 5 + static_cast<std::size_t>(q)];
        if (c[static_cast<std::size_t>(q)] >= code_count) {
          info->fault = "table entry of case " + std::to_string(code) + " uses an unknown vertex code";
          return info;
        }
      }
      info->listed.push_back(c);
      const int parity = sort_with_parity(c);
      for (int o = 0; o < 5; ++o) {
        EntryFacet f;
        int m = 0;
        for (int q = 0; q < 5; ++q)
          if (q != o) f.codes[static_cast<std::size_t>(m++)] = c[static_cast<std::size_t>(q)];
        // Facet opposite sorted position o: (-1)^o times the simplex's sign relative to `c`.
        f.sign = static_cast<std::int8_t>((o & 1) ? -parity : parity);
        f.simplex = static_cast<std::uint16_t>(s);
        f.has_node = false;
        for (const std::uint8_t x : f.codes) f.has_node = f.has_node || x >= two_e;
        facets.push_back(f);
      }
      for (const std::uint8_t x : c) used[x] = true;
    }
    for (int x = 0; x < code_count; ++x)
      if (used[static_cast<std::size_t>(x)]) info->codes.push_back(static_cast<std::uint8_t>(x));
    if (uniform) info->table_sign = table_signs(info->listed);
    std::sort(facets.begin(), facets.end(), [](const EntryFacet& a, const EntryFacet& b) {
      const std::uint32_t pa = a.packed(), pb = b.packed();
      return pa != pb ? pa < pb : a.simplex < b.simplex;
    });
    for (std::size_t i = 0; i < facets.size();) {
      std::size_t j = i + 1;
      while (j < facets.size() && facets[j].packed() == facets[i].packed()) ++j;
      std::uint32_t mask = 0;
      for (auto c : facets[i].codes) mask |= code_mask[c];
      const int on = facet_of(mask);
      if (j - i == 1) {
        (on >= 0 ? info->on_facet[static_cast<std::size_t>(on)] : info->loose).push_back(facets[i]);
      } else if (j - i > 2 || on >= 0 || facets[i].sign == facets[i + 1].sign) {
        info->fault = "table entry of case " + std::to_string(code) + ": a facet of simplex " +
                      std::to_string(facets[i].simplex) +
                      (j - i > 2 ? " is used by three or more of its simplices"
                       : on >= 0 ? " on the cell's boundary is used twice"
                                 : " is shared with the same orientation");
      } else {
        ++info->internal_pairs;
      }
      i = j;
    }
    info->loose.shrink_to_fit();
    for (auto& f : info->on_facet) f.shrink_to_fit();
    info->listed.shrink_to_fit();
    info->codes.shrink_to_fit();
    std::size_t n_once = info->loose.size();
    for (const auto& f : info->on_facet) {
      info->facet_offset.push_back(n_once);
      n_once += f.size();
    }
    info->kinds = std::make_unique<std::atomic<std::uint32_t>[]>(n_once);
    for (std::size_t i = 0; i < n_once; ++i) info->kinds[i].store(EntryInfo::kUnknown, std::memory_order_relaxed);
    return info;
  }

  // The orientation of each listed simplex at the table's vertex positions in index space,
  // relative to the cell's lowest node (a node at twice its offset, a crossing at the sum of its
  // edge's two ends: the orientation check's doubled coordinates, shifted by twice the cell's
  // corner, which leaves every orientation as it is).
  std::vector<std::int8_t> table_signs(const std::vector<std::array<std::uint8_t, 5>>& listed) const {
    auto at = [&](int v) {
      const std::int64_t off = node_offset[static_cast<std::size_t>(v % nv)];
      return std::array<std::int64_t, 4>{off % nx, off / nx % ny, off / (nx * ny), v / nv};
    };
    std::vector<std::array<std::int64_t, 4>> position(static_cast<std::size_t>(code_count));
    for (int code = 0; code < code_count; ++code) {
      std::array<std::int64_t, 4> a, b;
      if (code >= two_e) {
        a = b = at(code - two_e);
      } else {
        const auto e = poly.edges[static_cast<std::size_t>(code / 2)];
        a = at(e[0]);
        b = at(e[1]);
      }
      for (std::size_t c = 0; c < 4; ++c) position[static_cast<std::size_t>(code)][c] = a[c] + b[c];
    }
    std::vector<std::int8_t> sign;
    sign.reserve(listed.size());
    for (const auto& l : listed) {
      std::array<std::array<std::int64_t, 4>, 5> p;
      for (std::size_t q = 0; q < 5; ++q) p[q] = position[l[q]];
      sign.push_back(static_cast<std::int8_t>(small_integer_orientation(p)));
    }
    return sign;
  }

  std::uint8_t map_code(std::uint8_t c, const Correspondence& corr) const {
    if (c >= two_e) return static_cast<std::uint8_t>(two_e + corr.vertex[static_cast<std::size_t>(c - two_e)]);
    const auto e = poly.edges[c / 2];
    const int u = corr.vertex[static_cast<std::size_t>(e[0])], w = corr.vertex[static_cast<std::size_t>(e[1])];
    return static_cast<std::uint8_t>(2 * edge_index[static_cast<std::size_t>(u)][static_cast<std::size_t>(w)] + c % 2);
  }

  // Entry A and entry B on their common face: the same facets with opposite orientation once
  // the cells' signs are applied (relative sign r = sign A * sign B).
  FaceResult compare_face(const EntryInfo& a, const EntryInfo& b, const Correspondence& corr, int r) const {
    std::vector<EntryFacet> mapped = a.on_facet[static_cast<std::size_t>(corr.facet_a)];
    for (auto& f : mapped) {
      for (auto& c : f.codes) c = map_code(c, corr);
      f.sign = static_cast<std::int8_t>(f.sign * sort_with_parity(f.codes));
    }
    std::sort(mapped.begin(), mapped.end(),
              [](const EntryFacet& x, const EntryFacet& y) { return x.packed() < y.packed(); });
    const auto& other = b.on_facet[static_cast<std::size_t>(corr.facet_b)];
    FaceResult res;
    std::size_t i = 0, j = 0;
    while (i < mapped.size() || j < other.size()) {
      if (j == other.size() || (i < mapped.size() && mapped[i].packed() < other[j].packed())) {
        ++res.unmatched;
        ++i;
      } else if (i == mapped.size() || other[j].packed() < mapped[i].packed()) {
        ++res.unmatched;
        ++j;
      } else {
        (mapped[i].sign * other[j].sign == -r ? res.opposite : res.same) += 1;
        ++i;
        ++j;
      }
    }
    return res;
  }

  // Interval digits of one step at every node (interval_digit, as extraction).
  void step_digits(std::span<const double> v, std::vector<std::uint8_t>& d) const {
    d.resize(v.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, v.size(), 16384), [&](const auto& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i)
        d[i] = static_cast<std::uint8_t>(interval_digit(v[i], ctx.alpha, ctx.beta));
    });
  }

  std::uint64_t all_above_code() const {
    std::uint64_t p = 1;
    for (int v = 0; v < tv; ++v) p *= 3;
    return p - 1;  // all digits 2 (is_trivial_case)
  }

  std::uint64_t code_of(const PairCells& p, std::size_t c) const {
    return p.cls[c] == kCrossed ? p.code[c] : p.cls[c] == kAllAbove ? all_above_code() : 0;
  }

  // Every cell's class into now.cls, and the case code of each crossed cell (interval_digit,
  // vertex 0 least significant, as extraction) into now.code; returns the crossed cells,
  // ascending. The later step's digits are kept: they are the next pair's earlier step.
  std::vector<std::uint32_t> classify_cells(std::size_t k, std::span<const double> v0,
                                            std::span<const double> v1) {
    if (v0.size() != static_cast<std::size_t>(nodes) || v1.size() != static_cast<std::size_t>(nodes))
      throw std::logic_error("FacetCertificate: step values do not match the grid");
    if (digits_step != k) step_digits(v0, digits);
    const std::vector<std::uint8_t>& d0 = digits;
    std::vector<std::uint8_t>& d1 = digits_next;
    // One bit per node for its two digits: a cell is all below (all above) exactly when its
    // nodes' bits OR to bit 0 (bit 8); is_trivial_case's two codes.
    std::vector<std::uint16_t>& bit = node_bit;
    d1.resize(v1.size());
    bit.resize(v1.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, bit.size(), 16384), [&](const auto& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) {
        d1[i] = static_cast<std::uint8_t>(interval_digit(v1[i], ctx.alpha, ctx.beta));
        bit[i] = static_cast<std::uint16_t>(1u << (d0[i] + 3 * d1[i]));
      }
    });
    std::array<std::uint64_t, 9> pow3{};
    pow3[0] = 1;
    for (std::size_t i = 1; i < pow3.size(); ++i) pow3[i] = pow3[i - 1] * 3;
    const std::uint64_t later = pow3[static_cast<std::size_t>(nv)];
    auto settle = [&](std::int64_t c, std::uint32_t bits, const auto& node_at, std::vector<std::uint32_t>& out) {
      const std::size_t ci = static_cast<std::size_t>(c);
      if (bits == 1u || bits == 1u << 8) {
        now.cls[ci] = bits == 1u ? kAllBelow : kAllAbove;
        return;
      }
      std::uint64_t lo = 0, hi = 0;
      for (int v = 0; v < nv; ++v) {
        const std::size_t n = static_cast<std::size_t>(node_at(v));
        lo += d0[n] * pow3[static_cast<std::size_t>(v)];
        hi += d1[n] * pow3[static_cast<std::size_t>(v)];
      }
      now.cls[ci] = kCrossed;
      now.code[ci] = lo + hi * later;
      out.push_back(static_cast<std::uint32_t>(c));
    };
    // Structured grids row by row (a row's cells read contiguous runs of each corner's bits).
    const std::int64_t rows = uniform ? cy * cz : 0;
    const std::int64_t rows_per_chunk = uniform ? std::max<std::int64_t>(1, kChunk / cx) : 0;
    const std::int64_t chunks =
        uniform ? (rows + rows_per_chunk - 1) / rows_per_chunk : (cells + kChunk - 1) / kChunk;
    std::vector<std::vector<std::uint32_t>> crossed(static_cast<std::size_t>(chunks));
    tbb::parallel_for(std::int64_t{0}, chunks, [&](std::int64_t ch) {
      auto& out = crossed[static_cast<std::size_t>(ch)];
      if (uniform) {
        std::array<std::int64_t, 8> o = node_offset;
        // A row's bits in a pass of its own over eight contiguous runs (vectorizable), then the
        // few crossed cells settled.
        std::vector<std::uint16_t> row(static_cast<std::size_t>(cx));
        for (std::int64_t r = ch * rows_per_chunk; r < std::min(rows, (ch + 1) * rows_per_chunk); ++r) {
          const std::int64_t nb = nx * (r % cy + ny * (r / cy)), cb = r * cx;
          const std::uint16_t* b = bit.data() + nb;
          const std::uint16_t *p0 = b + o[0], *p1 = b + o[1], *p2 = b + o[2], *p3 = b + o[3],
                              *p4 = b + o[4], *p5 = b + o[5], *p6 = b + o[6], *p7 = b + o[7];
          for (std::int64_t i = 0; i < cx; ++i)
            row[static_cast<std::size_t>(i)] =
                static_cast<std::uint16_t>(p0[i] | p1[i] | p2[i] | p3[i] | p4[i] | p5[i] | p6[i] | p7[i]);
          for (std::int64_t i = 0; i < cx; ++i)
            settle(cb + i, row[static_cast<std::size_t>(i)],
                   [&](int v) { return nb + i + o[static_cast<std::size_t>(v)]; }, out);
        }
      } else {
        for (std::int64_t c = ch * kChunk; c < std::min(cells, (ch + 1) * kChunk); ++c) {
          const std::int64_t* nd = &table_nodes[static_cast<std::size_t>(c * nv)];
          std::uint32_t bits = 0;
          for (int v = 0; v < nv; ++v) bits |= bit[static_cast<std::size_t>(nd[v])];
          settle(c, bits, [&](int v) { return nd[v]; }, out);
        }
      }
    });
    std::swap(digits, digits_next);
    digits_step = k + 1;
    std::vector<std::uint32_t> all;
    for (const auto& c : crossed) all.insert(all.end(), c.begin(), c.end());
    return all;
  }

  // The entries of the crossed cells' cases, analysed (in parallel) where not yet cached.
  std::vector<const EntryInfo*> crossed_entries(const std::vector<std::uint32_t>& crossed) {
    std::vector<const EntryInfo*> out(crossed.size(), nullptr);
    std::vector<std::uint64_t> missing;
    // A direct-mapped memo in front of the map: a pair meets few distinct cases.
    std::array<std::pair<std::uint64_t, const EntryInfo*>, 1024> memo;
    memo.fill({~std::uint64_t{0}, nullptr});
    auto look = [&](std::uint64_t code) {
      auto& slot = memo[(code * 0x9E3779B97F4A7C15ull) >> 54];
      if (slot.first != code) {
        const auto it = entries.find(code);
        if (it == entries.end()) return static_cast<const EntryInfo*>(nullptr);
        slot = {code, it->second.get()};
      }
      return slot.second;
    };
    for (std::size_t i = 0; i < crossed.size(); ++i) {
      const std::uint64_t code = now.code[crossed[i]];
      out[i] = look(code);
      if (!out[i]) missing.push_back(code);
    }
    if (missing.empty()) return out;
    std::sort(missing.begin(), missing.end());
    missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
    std::vector<std::unique_ptr<EntryInfo>> made(missing.size());
    tbb::parallel_for(std::size_t{0}, missing.size(), [&](std::size_t i) { made[i] = analyse(missing[i]); });
    for (std::size_t i = 0; i < missing.size(); ++i) entries.emplace(missing[i], std::move(made[i]));
    for (std::size_t i = 0; i < crossed.size(); ++i)
      if (!out[i]) out[i] = entries.at(now.code[crossed[i]]).get();
    return out;
  }

  const EntryInfo* info(std::uint64_t code) const {
    if (is_trivial_case(code, tv)) return nullptr;
    return entries.at(code).get();
  }

  std::string key_text(const VertexKey& k) const {
    std::ostringstream os;
    if (k.is_node()) os << "node " << k.a;
    else os << "edge " << k.a << "-" << k.b << (k.level ? " beta" : " alpha");
    return os.str();
  }

  // Classifies a facet used once (codes of cell `c`), as check_facets does.
  void classify(Tally& t, const EntryFacet& f, std::atomic<std::uint32_t>& cached,
                const std::array<std::uint32_t, 96>& index_of, const SimplexMesh4& local,
                std::int64_t st_cell, std::int64_t simplex) const {
    std::array<VertexKey, 4> keys;
    std::array<double, 4> values;
    auto gather = [&] {
      for (int v = 0; v < 4; ++v) {
        const std::uint32_t i = index_of[f.codes[static_cast<std::size_t>(v)]];
        keys[static_cast<std::size_t>(v)] = local.keys[i];
        values[static_cast<std::size_t>(v)] = local.values[i];
      }
    };
    ++t.n.facets;
    std::uint32_t kinds = f.has_node ? EntryInfo::kUnknown : cached.load(std::memory_order_relaxed);
    if (kinds == EntryInfo::kUnknown) {
      gather();
      kinds = classifier.facet_kinds(keys, values);
      if (!f.has_node) cached.store(kinds, std::memory_order_relaxed);
    }
    if (!count_boundary_facet(t.n, kinds)) {
      gather();
      t.offend(kCrack, st_cell, simplex, [&] {
        std::ostringstream os;
        os << "used once but on no boundary (a crack): facet (";
        for (int v = 0; v < 4; ++v) os << (v ? ", " : "") << key_text(keys[static_cast<std::size_t>(v)]);
        os << ") of simplex " << simplex;
        return os.str();
      });
    }
  }

  // One cell: its output simplices (local indices `mine`) against its entry. Returns the
  // cell's sign (+1: the entry's orientation, -1: the opposite one), 0 if they differ.
  // A cell that matches writes each simplex's certified table sign into `table_sign` (local
  // simplex index; orientation_certified.hpp), when that is not empty.
  int verify_cell(Tally& t, std::size_t k, std::int64_t c, std::uint64_t code, const EntryInfo* e,
                  std::span<const std::uint32_t> mine, const SimplexMesh4& local,
                  std::uint64_t first_simplex, bool first_pair, bool last_pair,
                  std::span<std::int8_t> table_sign) const {
    // Entry simplex j appears as cell simplex `at` with the cell's sign.
    auto certify = [&](std::size_t j, std::uint32_t at, int sign) {
      if (!table_sign.empty() && !e->table_sign.empty())
        table_sign[at] = static_cast<std::int8_t>(handedness * sign * e->table_sign[j]);
    };
    const std::int64_t st_cell = c + static_cast<std::int64_t>(k) * cells;
    const std::size_t expected = e ? e->listed.size() : 0;
    auto global = [&](std::size_t i) { return static_cast<std::int64_t>(first_simplex + mine[i]); };
    const std::int64_t first_global = mine.empty() ? -1 : global(0);
    if (e && !e->fault.empty()) {
      t.offend(kEntryFault, st_cell, first_global, [&] { return e->fault; });
      return 0;
    }
    if (mine.size() != expected) {
      t.offend(kNotTheEntry, st_cell, first_global, [&] {
        return "cell " + std::to_string(st_cell) + " has " + std::to_string(mine.size()) +
               " simplices, its table entry (case " + std::to_string(code) + ") " +
               std::to_string(expected);
      });
      return 0;
    }
    if (!e || expected == 0) return 1;
    const std::array<std::int64_t, 8> nd = nodes_of(c);
    std::array<SpaceTimeNode, 16> st{};
    for (int v = 0; v < tv; ++v)
      st[static_cast<std::size_t>(v)] =
          space_time_node(nd[static_cast<std::size_t>(v % nv)], k + static_cast<std::size_t>(v / nv), nodes);
    std::array<std::uint32_t, 96> index_of;
    index_of.fill(~std::uint32_t{0});
    // The common case, without sorting: the cell lists its entry's simplices in the entry's
    // order, each as the entry lists it (sign +1) or with its last two vertices swapped (sign
    // -1, how extraction flips a negatively oriented cell).
    {
      std::array<VertexKey, 96> key_of;
      for (const std::uint8_t code : e->codes) key_of[code] = iso_vertex_key(poly, code, st);
      auto matches = [&](std::size_t j, int sign) {
        const auto& out = local.simplices[mine[j]];
        const auto& l = e->listed[j];
        for (std::size_t q = 0; q < 5; ++q) {
          const std::size_t from = sign > 0 || q < 3 ? q : 7 - q;  // 3 <-> 4 when flipped
          const std::uint8_t code = l[from];
          if (local.keys[out[q]] != key_of[code] ||
              (index_of[code] != ~std::uint32_t{0} && index_of[code] != out[q]))
            return false;
        }
        for (std::size_t q = 0; q < 5; ++q)
          index_of[l[sign > 0 || q < 3 ? q : 7 - q]] = out[q];
        return true;
      };
      const int sign = matches(0, 1) ? 1 : matches(0, -1) ? -1 : 0;
      bool all = sign != 0;
      for (std::size_t j = 1; j < expected && all; ++j) all = matches(j, sign);
      if (all) {
        count_cell_facets(t, *e, index_of, local, st_cell, c, first_pair, last_pair,
                          [&](std::size_t j) { return global(j); });
        for (std::size_t j = 0; j < expected; ++j) certify(j, mine[j], sign);
        return sign;
      }
      index_of.fill(~std::uint32_t{0});
    }
    std::array<std::pair<VertexKey, std::uint8_t>, 96> kc;
    const std::size_t ncodes = e->codes.size();
    for (std::size_t i = 0; i < ncodes; ++i)
      kc[i] = {iso_vertex_key(poly, e->codes[i], st), e->codes[i]};
    std::sort(kc.begin(), kc.begin() + static_cast<std::ptrdiff_t>(ncodes));
    std::vector<std::array<std::uint8_t, 5>> got(expected);
    std::vector<std::int8_t> got_parity(expected);
    for (std::size_t j = 0; j < expected; ++j) {
      const auto& s = local.simplices[mine[j]];
      for (int q = 0; q < 5; ++q) {
        const std::uint32_t idx = s[static_cast<std::size_t>(q)];
        const VertexKey& key = local.keys[idx];
        const auto it = std::lower_bound(kc.begin(), kc.begin() + static_cast<std::ptrdiff_t>(ncodes), key,
                                         [](const auto& p, const VertexKey& x) { return p.first < x; });
        if (it == kc.begin() + static_cast<std::ptrdiff_t>(ncodes) || it->first != key ||
            (index_of[it->second] != ~std::uint32_t{0} && index_of[it->second] != idx)) {
          t.offend(kNotTheEntry, st_cell, global(j), [&] {
            return "simplex " + std::to_string(global(j)) + " of cell " + std::to_string(st_cell) +
                   " uses a point (" + key_text(key) + ") that is no vertex of its table entry (case " +
                   std::to_string(code) + ")";
          });
          return 0;
        }
        index_of[it->second] = idx;
        got[j][static_cast<std::size_t>(q)] = it->second;
      }
      got_parity[j] = static_cast<std::int8_t>(sort_with_parity(got[j]));
    }
    // The entry's simplices sorted (kept out of the cache: only this path needs them).
    std::vector<std::array<std::uint8_t, 5>> e_sorted(e->listed);
    std::vector<std::int8_t> e_parity(expected);
    for (std::size_t j = 0; j < expected; ++j) e_parity[j] = static_cast<std::int8_t>(sort_with_parity(e_sorted[j]));
    int sign = got_parity[0] * e_parity[0];
    bool in_order = true;
    for (std::size_t j = 0; j < expected && in_order; ++j)
      in_order = got[j] == e_sorted[j] && got_parity[j] == sign * e_parity[j];
    std::vector<std::size_t> out_of(expected);  // entry simplex -> position in `mine`
    std::iota(out_of.begin(), out_of.end(), std::size_t{0});
    if (!in_order) {
      std::vector<std::uint32_t> order(expected);
      std::iota(order.begin(), order.end(), 0u);
      std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return std::tie(got[a], got_parity[a]) < std::tie(got[b], got_parity[b]);
      });
      // With one sign for the whole cell, sorting by (codes, parity) pairs the same simplices
      // up to orientation; the orientation is checked per simplex below.
      std::vector<std::uint32_t> entry_order(expected);
      std::iota(entry_order.begin(), entry_order.end(), 0u);
      std::vector<std::uint32_t> got_order = order;
      auto by_codes = [](const auto& v) {
        return [&v](std::uint32_t a, std::uint32_t b) { return v[a] < v[b]; };
      };
      std::stable_sort(entry_order.begin(), entry_order.end(), by_codes(e_sorted));
      std::stable_sort(got_order.begin(), got_order.end(), by_codes(got));
      // The cell's sign: its first simplex against the entry simplex with the same vertices
      // (not entry simplex 0: the cell may list its simplices in another order).
      for (std::size_t i = 0; i < expected; ++i)
        if (got_order[i] == 0 && got[0] == e_sorted[entry_order[i]]) sign = got_parity[0] * e_parity[entry_order[i]];
      for (std::size_t i = 0; i < expected; ++i) {
        const std::uint32_t ej = entry_order[i], gj = got_order[i];
        if (got[gj] != e_sorted[ej]) {
          t.offend(kNotTheEntry, st_cell, global(gj), [&] {
            return "simplex " + std::to_string(global(gj)) + " of cell " + std::to_string(st_cell) +
                   " is not a simplex of its table entry (case " + std::to_string(code) +
                   "): a simplex dropped, duplicated or re-triangulated";
          });
          return 0;
        }
        if (got_parity[gj] != sign * e_parity[ej]) {
          t.offend(kNotTheEntry, st_cell, global(gj), [&] {
            return "simplex " + std::to_string(global(gj)) + " of cell " + std::to_string(st_cell) +
                   " has the other orientation than the rest of its cell";
          });
          return 0;
        }
        out_of[ej] = gj;
      }
    }
    count_cell_facets(t, *e, index_of, local, st_cell, c, first_pair, last_pair,
                      [&](std::size_t j) { return global(out_of[j]); });
    for (std::size_t j = 0; j < expected; ++j) certify(j, mine[out_of[j]], sign);
    return sign;
  }

  // The facets of a cell that matches its entry: its internal pairs, and those used once on no
  // face or on a face without a neighbour, classified. `simplex_of(j)`: entry simplex j's
  // global index.
  template <class SimplexOf>
  void count_cell_facets(Tally& t, const EntryInfo& e, const std::array<std::uint32_t, 96>& index_of,
                         const SimplexMesh4& local, std::int64_t st_cell, std::int64_t c,
                         bool first_pair, bool last_pair, const SimplexOf& simplex_of) const {
    t.n.facets += e.internal_pairs;
    t.n.interior += e.internal_pairs;
    for (std::size_t i = 0; i < e.loose.size(); ++i)
      classify(t, e.loose[i], e.kinds[i], index_of, local, st_cell, simplex_of(e.loose[i].simplex));
    std::uint32_t open = open_faces[static_cast<std::size_t>(c)];
    if (first_pair) open |= 1u << time_low;
    if (last_pair) open |= 1u << time_high;
    for (std::size_t f = 0; f < facet_mask.size(); ++f)
      if (open >> f & 1)
        for (std::size_t i = 0; i < e.on_facet[f].size(); ++i)
          classify(t, e.on_facet[f][i], e.kinds[e.facet_offset[f] + i], index_of, local, st_cell,
                   simplex_of(e.on_facet[f][i].simplex));
  }

  void tally_face(Tally& t, const FaceResult& r, std::int64_t st_cell_a, std::int64_t st_cell_b) const {
    t.n.facets += r.opposite + r.same + r.unmatched;
    t.n.interior += r.opposite + r.same;
    t.n.same_orientation += r.same;
    t.n.unmatched += r.unmatched;
    if (r.unmatched)
      t.offend(kCrack, st_cell_a, -1, [&] {
        return "cells " + std::to_string(st_cell_a) + " and " + std::to_string(st_cell_b) +
               ": their table entries differ on the common face (" + std::to_string(r.unmatched) +
               " facets used once; a crack)";
      });
    if (r.same)
      t.offend(kSameOrientation, st_cell_a, -1, [&] {
        return "cells " + std::to_string(st_cell_a) + " and " + std::to_string(st_cell_b) + ": " +
               std::to_string(r.same) + " facets of their common face shared with the same orientation";
      });
  }

  static std::uint64_t face_key(std::uint64_t a, std::uint64_t b, std::uint8_t corr, int r) {
    return a | b << 26 | std::uint64_t{corr} << 52 | std::uint64_t{r < 0} << 60;
  }

  struct FaceJob {
    std::uint64_t key;
    std::int64_t a, b;  // space-time cells
  };

  // Tallies the faces of chunk `ch` that are cached; returns the others in `misses`.
  template <class Each>
  void face_chunk(Tally& t, std::vector<FaceJob>& misses, const Each& each) const {
    // A small direct-mapped memo in front of the map: a chunk meets few distinct pairings.
    std::array<std::pair<std::uint64_t, const FaceResult*>, 256> memo;
    memo.fill({~std::uint64_t{0}, nullptr});
    each([&](const FaceJob& j) {
      auto& slot = memo[(j.key * 0x9E3779B97F4A7C15ull) >> 56];
      if (slot.first != j.key) {
        const auto it = faces.find(j.key);
        if (it == faces.end()) {
          misses.push_back(j);
          return;
        }
        slot = {j.key, &it->second};
      }
      tally_face(t, *slot.second, j.a, j.b);
    });
  }

  // The face pairings not cached yet, decided (in parallel) and tallied.
  void run_misses(const std::vector<std::vector<FaceJob>>& misses, Tally& t) {
    std::vector<std::uint64_t> keys;
    for (const auto& m : misses)
      for (const FaceJob& j : m) keys.push_back(j.key);
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    std::vector<FaceResult> made(keys.size());
    tbb::parallel_for(std::size_t{0}, keys.size(), [&](std::size_t i) {
      const std::uint64_t key = keys[i];
      const std::uint64_t ca = key & ((1ull << 26) - 1), cb = key >> 26 & ((1ull << 26) - 1);
      const Correspondence& corr = corrs[key >> 52 & 0xff];
      EntryInfo blank;
      blank.on_facet.resize(poly.facets.size());
      const EntryInfo* ea = info(ca);
      const EntryInfo* eb = info(cb);
      made[i] = compare_face(ea ? *ea : blank, eb ? *eb : blank, corr, (key >> 60 & 1) ? -1 : 1);
    });
    for (std::size_t i = 0; i < keys.size(); ++i) faces.emplace(keys[i], made[i]);
    for (const auto& m : misses)
      for (const FaceJob& j : m) tally_face(t, faces.at(j.key), j.a, j.b);
  }

  // The smallest key two points share, if any. Keys whose nodes fit in 31 bits and whose level
  // is 0 or 1 are sorted as one number each, (a, b, level) in the order of VertexKey's.
  std::vector<std::uint64_t> packed_keys;
  std::optional<VertexKey> duplicate_key(const std::vector<VertexKey>& keys) {
    constexpr SpaceTimeNode kFits = SpaceTimeNode{1} << 31;
    const bool fit = std::all_of(keys.begin(), keys.end(), [](const VertexKey& x) {
      return x.a < kFits && x.b < kFits && x.level <= 1;
    });
    if (!fit) {
      std::vector<VertexKey> sorted = keys;
      tbb::parallel_sort(sorted.begin(), sorted.end());
      const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
      return dup == sorted.end() ? std::nullopt : std::optional<VertexKey>(*dup);
    }
    packed_keys.resize(keys.size());
    for (std::size_t i = 0; i < keys.size(); ++i)
      packed_keys[i] = std::uint64_t{keys[i].a} << 32 | std::uint64_t{keys[i].b} << 1 | keys[i].level;
    tbb::parallel_sort(packed_keys.begin(), packed_keys.end());
    const auto dup = std::adjacent_find(packed_keys.begin(), packed_keys.end());
    if (dup == packed_keys.end()) return std::nullopt;
    return VertexKey{*dup >> 32, (*dup >> 1) & (kFits - 1), static_cast<std::uint8_t>(*dup & 1)};
  }

  // A checked cell: crossed, or named by simplices (local indices order[begin, end)).
  struct Candidate {
    std::uint32_t cell, begin, end;
    const EntryInfo* entry;  // null for a cell whose case is trivial
  };

  // The pair's simplices by cell, in output order within a cell: local simplex indices in
  // `order`, one run per cell, ascending by cell. Simplices naming no cell of the pair are left
  // out; the first of them is returned (-1 if none).
  std::int64_t group_by_cell(const SimplexMesh4& local, std::uint64_t base, std::vector<std::uint32_t>& order,
                             std::vector<Candidate>& runs) const {
    const std::size_t n = local.simplices.size();
    order.clear();
    order.reserve(n);
    std::int64_t stray = -1;
    bool ascending = true;
    std::uint64_t last = 0;
    for (std::size_t s = 0; s < n; ++s) {
      const std::uint64_t cell = s < local.simplex_cell.size() ? local.simplex_cell[s] : ~std::uint64_t{0};
      if (cell < base || cell - base >= static_cast<std::uint64_t>(cells)) {
        if (stray < 0) stray = static_cast<std::int64_t>(s);
        continue;
      }
      ascending = ascending && cell >= last;
      last = cell;
      order.push_back(static_cast<std::uint32_t>(s));
    }
    // Extraction writes cells in order; anything else is grouped (stably, so each cell keeps
    // its output order).
    if (!ascending)
      std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return local.simplex_cell[a] < local.simplex_cell[b];
      });
    runs.clear();
    for (std::size_t i = 0; i < order.size();) {
      const std::uint64_t cell = local.simplex_cell[order[i]];
      std::size_t j = i + 1;
      while (j < order.size() && local.simplex_cell[order[j]] == cell) ++j;
      runs.push_back({static_cast<std::uint32_t>(cell - base), static_cast<std::uint32_t>(i),
                      static_cast<std::uint32_t>(j), nullptr});
      i = j;
    }
    return stray;
  }

  void add(std::size_t k, const SimplexMesh4& local, std::uint64_t first_simplex,
           std::span<const double> v0, std::span<const double> v1, std::span<std::int8_t> table_sign) {
    if (!table_sign.empty() && table_sign.size() != local.simplices.size())
      throw std::logic_error("FacetCertificate: one table sign per simplex");
    std::fill(table_sign.begin(), table_sign.end(), std::int8_t{0});
    Tally pair_tally;
    // No two points share a key (cells then share points exactly when they share keys).
    if (const auto dup = duplicate_key(local.keys))
      pair_tally.offend(kNotTheEntry, static_cast<std::int64_t>(k) * cells, -1,
                        [&] { return "two points share the vertex key " + key_text(*dup); });
    // This pair's cells start from the defaults (they hold the pair before last).
    for (const std::uint32_t c : now.checked) {
      now.sign[c] = 1;
      now.busy[c] = 0;
    }
    now.checked.clear();
    now.busy_list.clear();
    const std::vector<std::uint32_t> crossed = classify_cells(k, v0, v1);
    const std::vector<const EntryInfo*> crossed_entry = crossed_entries(crossed);
    const std::uint64_t base = static_cast<std::uint64_t>(k) * static_cast<std::uint64_t>(cells);
    std::vector<std::uint32_t> order;
    std::vector<Candidate> runs;
    const std::int64_t stray = group_by_cell(local, base, order, runs);
    if (stray >= 0)
      pair_tally.offend(kNotTheEntry, static_cast<std::int64_t>(base), static_cast<std::int64_t>(first_simplex) + stray, [&] {
        return "simplex " + std::to_string(first_simplex + static_cast<std::uint64_t>(stray)) +
               " names no cell of its step pair";
      });
    // Every cell that is crossed or has simplices (both lists ascending); the others are
    // trivial and empty, as they should be.
    std::vector<Candidate> todo;
    todo.reserve(std::max(crossed.size(), runs.size()));
    for (std::size_t i = 0, j = 0; i < crossed.size() || j < runs.size();) {
      if (j == runs.size() || (i < crossed.size() && crossed[i] < runs[j].cell)) {
        todo.push_back({crossed[i], 0, 0, crossed_entry[i]});
        ++i;
      } else if (i == crossed.size() || runs[j].cell < crossed[i]) {
        todo.push_back(runs[j]);
        ++j;
      } else {
        todo.push_back({crossed[i], runs[j].begin, runs[j].end, crossed_entry[i]});
        ++i;
        ++j;
      }
    }
    const bool first_pair = k == ctx.first_step, last_pair = k + 1 == ctx.last_step;
    constexpr std::size_t kCellChunk = 128;  // checked cells per task (fixed: output ignores threads)
    const std::size_t chunks = (todo.size() + kCellChunk - 1) / kCellChunk;
    std::vector<Tally> parts(chunks);
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t ch) {
      Tally& t = parts[ch];
      for (std::size_t i = ch * kCellChunk; i < std::min(todo.size(), (ch + 1) * kCellChunk); ++i) {
        const Candidate& d = todo[i];
        const std::size_t ci = d.cell;
        now.busy[ci] = d.entry && !d.entry->empty();
        now.sign[ci] = static_cast<std::int8_t>(
            verify_cell(t, k, d.cell, code_of(now, ci), d.entry,
                        std::span<const std::uint32_t>(order).subspan(d.begin, d.end - d.begin), local,
                        first_simplex, first_pair, last_pair, table_sign));
      }
    });
    for (const Tally& p : parts) pair_tally.merge(p);
    for (const Candidate& d : todo) {
      now.checked.push_back(d.cell);
      if (now.busy[d.cell]) now.busy_list.push_back(d.cell);
    }
    // Spatial faces, then the faces in step k shared with the previous pair.
    // Only faces with a busy cell on one side: each visited from its first busy cell.
    const std::vector<std::uint32_t>& busy = now.busy_list;
    std::vector<std::uint32_t> time_cells = busy;  // cells busy in this pair or the previous
    if (have_prev)
      for (const std::uint32_t c : prev.busy_list)
        if (!now.busy[c]) time_cells.push_back(c);
    const std::int64_t fchunks = (static_cast<std::int64_t>(busy.size()) + kChunk - 1) / kChunk;
    const std::int64_t tchunks =
        have_prev ? (static_cast<std::int64_t>(time_cells.size()) + kChunk - 1) / kChunk : 0;
    const std::int64_t all = fchunks + tchunks;
    std::vector<std::vector<FaceJob>> misses(static_cast<std::size_t>(all));
    std::vector<Tally> face_parts(static_cast<std::size_t>(all));
    const std::int64_t sbase = static_cast<std::int64_t>(base);
    tbb::parallel_for(std::int64_t{0}, all, [&](std::int64_t ch) {
      Tally& t = face_parts[static_cast<std::size_t>(ch)];
      auto& miss = misses[static_cast<std::size_t>(ch)];
      if (ch < fchunks) {
        face_chunk(t, miss, [&](const auto& visit) {
          const std::size_t hi = std::min(busy.size(), static_cast<std::size_t>((ch + 1) * kChunk));
          for (std::size_t n = static_cast<std::size_t>(ch * kChunk); n < hi; ++n) {
            const std::uint32_t c = busy[n];
            for (std::uint32_t q = incident_begin[c]; q < incident_begin[c + 1]; ++q) {
              const Adjacency& a = adjacency[incident[q]];
              const std::size_t ia = static_cast<std::size_t>(a.a), ib = static_cast<std::size_t>(a.b);
              if (ia != c && now.busy[ia]) continue;  // visited from a
              const int sa = now.sign[ia], sb = now.sign[ib];
              if (sa == 0 || sb == 0) continue;
              visit(FaceJob{face_key(code_of(now, ia), code_of(now, ib), a.corr, sa * sb), a.a + sbase,
                            a.b + sbase});
            }
          }
        });
      } else {
        const std::int64_t cc = ch - fchunks;
        face_chunk(t, miss, [&](const auto& visit) {
          const std::size_t hi = std::min(time_cells.size(), static_cast<std::size_t>((cc + 1) * kChunk));
          for (std::size_t n = static_cast<std::size_t>(cc * kChunk); n < hi; ++n) {
            const std::size_t ci = time_cells[n];
            const std::int64_t c = static_cast<std::int64_t>(ci);
            const int sa = prev.sign[ci], sb = now.sign[ci];
            if (sa == 0 || sb == 0) continue;
            visit(FaceJob{face_key(code_of(prev, ci), code_of(now, ci), 0, sa * sb), c + sbase - cells, c + sbase});
          }
        });
      }
    });
    for (const Tally& p : face_parts) pair_tally.merge(p);
    run_misses(misses, pair_tally);
    total.merge(pair_tally);
    if (!last_pair) {
      std::swap(now, prev);
      have_prev = true;
    }
  }

  ConsistencyCheck finish(FacetCounts& n) const {
    ConsistencyCheck c;
    c.name = "facets";
    c.worst_kind = "simplex";
    n = total.n;
    c.checked = n.facets;
    c.failures = total.failures;
    c.passed = total.failures == 0;
    if (total.worst.rank != kNone) {
      c.worst = total.worst.what;
      c.worst_cell = total.worst.cell;
      c.worst_index = total.worst.simplex;
    }
    std::ostringstream d;
    d << n.facets << " facets: " << n.interior << " interior, boundary alpha " << n.on_alpha
      << ", beta " << n.on_beta << ", grid " << n.on_grid << ", t1 " << n.on_time_start
      << ", t2 " << n.on_time_end << "; cracks " << n.unmatched << ", overshared "
      << n.overshared << ", same-orientation pairs " << n.same_orientation;
    c.detail = d.str();
    return c;
  }
};

FacetCertificate::FacetCertificate(const VolumeContext& ctx, const BoundaryClassifier& classifier,
                                   const IntervalTable& table)
    : impl_(std::make_unique<Impl>(ctx, classifier, table)) {}
FacetCertificate::~FacetCertificate() = default;

void FacetCertificate::add(std::size_t k, const SimplexMesh4& local, std::uint64_t first_simplex,
                           std::span<const double> v0, std::span<const double> v1,
                           std::span<std::int8_t> table_sign) {
  impl_->add(k, local, first_simplex, v0, v1, table_sign);
}

ConsistencyCheck FacetCertificate::finish(FacetCounts& counts) const { return impl_->finish(counts); }

CertificateFindings FacetCertificate::findings() const {
  const Tally& t = impl_->total;
  return {t.n, t.failures, t.worst.rank, t.worst.cell, t.worst.simplex, t.worst.what};
}

void FacetCertificate::forget_findings() { impl_->total = Tally{}; }

void FacetCertificate::merge_findings(const CertificateFindings& f) {
  Tally t;
  t.n = f.n;
  t.failures = f.failures;
  t.worst = {f.rank, f.cell, f.simplex, f.what};
  impl_->total.merge(t);
}

}  // namespace tviv::detail
