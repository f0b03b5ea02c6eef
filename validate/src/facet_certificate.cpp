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

void add_counts(FacetCounts& a, const FacetCounts& b) {
  a.facets += b.facets;
  a.interior += b.interior;
  a.on_alpha += b.on_alpha;
  a.on_beta += b.on_beta;
  a.on_grid += b.on_grid;
  a.on_time_start += b.on_time_start;
  a.on_time_end += b.on_time_end;
  a.unmatched += b.unmatched;
  a.overshared += b.overshared;
  a.same_orientation += b.same_orientation;
}

struct Tally {
  FacetCounts n;
  std::uint64_t failures = 0;
  Offence worst;
  template <class What>
  void offend(int rank, std::int64_t cell, std::int64_t simplex, const What& what) {
    ++failures;
    if (worst.beaten_by(rank, cell, simplex)) worst = {rank, cell, simplex, what()};
  }
  void merge(const Tally& o) {
    add_counts(n, o.n);
    failures += o.failures;
    if (o.worst.rank != kNone && worst.beaten_by(o.worst.rank, o.worst.cell, o.worst.simplex))
      worst = o.worst;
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
  std::vector<std::int64_t> table_nodes;  // per cell: its nodes in table vertex order

  std::unordered_map<std::uint64_t, std::unique_ptr<const EntryInfo>> entries;
  std::unordered_map<std::uint64_t, FaceResult> faces;
  // The previous pair's case codes and cell signs (for the faces in the step two pairs share).
  std::vector<std::uint64_t> prev_codes;
  std::vector<std::int8_t> prev_signs;
  std::vector<std::uint32_t> prev_busy;  // its non-empty cells
  bool have_prev = false;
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
    table_nodes.resize(static_cast<std::size_t>(cells) * static_cast<std::size_t>(nv));
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, cells, 4096), [&](const auto& r) {
      for (std::int64_t c = r.begin(); c < r.end(); ++c) {
        const auto nd = cell_table_nodes(c);
        std::copy(nd.begin(), nd.begin() + nv, table_nodes.begin() + c * nv);
      }
    });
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

  // Case codes of every cell (interval_digit, vertex 0 least significant, as extraction). The
  // half of a code on the later step is kept for the next pair, whose earlier half it is.
  std::vector<std::uint32_t> later_half;
  std::size_t later_step = ~std::size_t{0};
  std::vector<std::uint64_t> case_codes(std::size_t k, std::span<const double> v0, std::span<const double> v1) {
    std::array<std::uint64_t, 16> pow3{};
    pow3[0] = 1;
    for (std::size_t i = 1; i < pow3.size(); ++i) pow3[i] = pow3[i - 1] * 3;
    const bool carried = later_step == k;
    std::vector<std::uint8_t> d0(carried ? 0 : v0.size()), d1(v1.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, v1.size(), 16384), [&](const auto& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) {
        if (!carried) d0[i] = static_cast<std::uint8_t>(interval_digit(v0[i], ctx.alpha, ctx.beta));
        d1[i] = static_cast<std::uint8_t>(interval_digit(v1[i], ctx.alpha, ctx.beta));
      }
    });
    std::vector<std::uint64_t> codes(static_cast<std::size_t>(cells));
    std::vector<std::uint32_t> later(static_cast<std::size_t>(cells));
    const std::size_t w = static_cast<std::size_t>(nv);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, codes.size(), 4096), [&](const auto& r) {
      for (std::size_t c = r.begin(); c < r.end(); ++c) {
        const std::int64_t* nd = &table_nodes[c * w];
        std::uint64_t lo = 0, hi = 0;
        for (std::size_t v = 0; v < w; ++v) {
          if (!carried) lo += d0[static_cast<std::size_t>(nd[v])] * pow3[v];
          hi += d1[static_cast<std::size_t>(nd[v])] * pow3[v];
        }
        if (carried) lo = later_half[c];
        codes[c] = lo + hi * pow3[w];
        later[c] = static_cast<std::uint32_t>(hi);
      }
    });
    later_half = std::move(later);
    later_step = k + 1;
    return codes;
  }

  // The entries of all cases of a pair, analysed (in parallel) where not yet cached.
  // Returns every cell's entry (null for trivial cases).
  std::vector<const EntryInfo*> fill_entries(const std::vector<std::uint64_t>& codes) {
    const std::int64_t chunks = (cells + kChunk - 1) / kChunk;
    std::vector<const EntryInfo*> per_cell(codes.size(), nullptr);
    std::vector<std::vector<std::uint64_t>> missing(static_cast<std::size_t>(chunks));
    tbb::parallel_for(std::int64_t{0}, chunks, [&](std::int64_t ch) {
      auto& out = missing[static_cast<std::size_t>(ch)];
      // A direct-mapped memo in front of the map: a chunk meets few distinct cases.
      std::array<std::pair<std::uint64_t, const EntryInfo*>, 256> memo;
      memo.fill({~std::uint64_t{0}, nullptr});
      for (std::int64_t c = ch * kChunk; c < std::min(cells, (ch + 1) * kChunk); ++c) {
        const std::uint64_t code = codes[static_cast<std::size_t>(c)];
        if (is_trivial_case(code, tv)) continue;
        auto& slot = memo[(code * 0x9E3779B97F4A7C15ull) >> 56];
        if (slot.first != code) {
          const auto it = entries.find(code);
          slot = {code, it == entries.end() ? nullptr : it->second.get()};
          if (!slot.second) out.push_back(code);
        }
        per_cell[static_cast<std::size_t>(c)] = slot.second;
      }
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
    });
    std::vector<std::uint64_t> all;
    for (auto& m : missing) all.insert(all.end(), m.begin(), m.end());
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    std::vector<std::unique_ptr<EntryInfo>> made(all.size());
    tbb::parallel_for(std::size_t{0}, all.size(), [&](std::size_t i) { made[i] = analyse(all[i]); });
    for (std::size_t i = 0; i < all.size(); ++i) entries.emplace(all[i], std::move(made[i]));
    if (!all.empty())
      tbb::parallel_for(std::int64_t{0}, chunks, [&](std::int64_t ch) {
        for (std::int64_t c = ch * kChunk; c < std::min(cells, (ch + 1) * kChunk); ++c) {
          const std::size_t ci = static_cast<std::size_t>(c);
          if (!per_cell[ci] && !is_trivial_case(codes[ci], tv)) per_cell[ci] = entries.at(codes[ci]).get();
        }
      });
    return per_cell;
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
  int verify_cell(Tally& t, std::size_t k, std::int64_t c, std::uint64_t code, const EntryInfo* e,
                  std::span<const std::uint32_t> mine, const SimplexMesh4& local,
                  std::uint64_t first_simplex, bool first_pair, bool last_pair) const {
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
    const std::int64_t* nd = &table_nodes[static_cast<std::size_t>(c) * static_cast<std::size_t>(nv)];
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
    const int sign = got_parity[0] * e_parity[0];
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

  void add(std::size_t k, const SimplexMesh4& local, std::uint64_t first_simplex,
           std::span<const double> v0, std::span<const double> v1) {
    Tally pair_tally;
    // No two points share a key (cells then share points exactly when they share keys).
    {
      std::vector<VertexKey> keys = local.keys;
      tbb::parallel_sort(keys.begin(), keys.end());
      const auto dup = std::adjacent_find(keys.begin(), keys.end());
      if (dup != keys.end())
        pair_tally.offend(kNotTheEntry, static_cast<std::int64_t>(k) * cells, -1,
                          [&] { return "two points share the vertex key " + key_text(*dup); });
    }
    const std::vector<std::uint64_t> codes = case_codes(k, v0, v1);
    const std::vector<const EntryInfo*> cell_entries = fill_entries(codes);
    // The pair's simplices by cell (in output order within a cell).
    std::vector<std::uint32_t> begin(static_cast<std::size_t>(cells) + 1, 0);
    const std::uint64_t base = static_cast<std::uint64_t>(k) * static_cast<std::uint64_t>(cells);
    std::int64_t stray = -1;
    for (std::size_t s = 0; s < local.simplices.size(); ++s) {
      const std::uint64_t cell = s < local.simplex_cell.size() ? local.simplex_cell[s] : ~std::uint64_t{0};
      if (cell < base || cell - base >= static_cast<std::uint64_t>(cells)) {
        if (stray < 0) stray = static_cast<std::int64_t>(s);
        continue;
      }
      ++begin[cell - base + 1];
    }
    if (stray >= 0)
      pair_tally.offend(kNotTheEntry, static_cast<std::int64_t>(base), static_cast<std::int64_t>(first_simplex) + stray, [&] {
        return "simplex " + std::to_string(first_simplex + static_cast<std::uint64_t>(stray)) +
               " names no cell of its step pair";
      });
    for (std::size_t c = 0; c < static_cast<std::size_t>(cells); ++c) begin[c + 1] += begin[c];
    std::vector<std::uint32_t> by_cell(begin.back());
    {
      std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
      for (std::size_t s = 0; s < local.simplices.size(); ++s) {
        const std::uint64_t cell = s < local.simplex_cell.size() ? local.simplex_cell[s] : ~std::uint64_t{0};
        if (cell < base || cell - base >= static_cast<std::uint64_t>(cells)) continue;
        by_cell[fill[cell - base]++] = static_cast<std::uint32_t>(s);
      }
    }
    const bool first_pair = k == ctx.first_step, last_pair = k + 1 == ctx.last_step;
    std::vector<std::int8_t> signs(static_cast<std::size_t>(cells), 1);
    std::vector<std::uint8_t> empty_cell(static_cast<std::size_t>(cells), 1);  // no simplex in its entry
    const std::int64_t chunks = (cells + kChunk - 1) / kChunk;
    std::vector<Tally> parts(static_cast<std::size_t>(chunks));
    tbb::parallel_for(std::int64_t{0}, chunks, [&](std::int64_t ch) {
      Tally& t = parts[static_cast<std::size_t>(ch)];
      for (std::int64_t c = ch * kChunk; c < std::min(cells, (ch + 1) * kChunk); ++c) {
        const std::size_t ci = static_cast<std::size_t>(c);
        const std::uint64_t code = codes[ci];
        const EntryInfo* e = cell_entries[ci];
        empty_cell[ci] = !e || e->empty();
        if (!e && begin[ci] == begin[ci + 1]) continue;  // trivial and empty, as it should be
        signs[ci] = static_cast<std::int8_t>(
            verify_cell(t, k, c, code, e, std::span<const std::uint32_t>(by_cell).subspan(begin[ci], begin[ci + 1] - begin[ci]),
                        local, first_simplex, first_pair, last_pair));
      }
    });
    for (const Tally& p : parts) pair_tally.merge(p);
    // Spatial faces, then the faces in step k shared with the previous pair.
    // Only faces with a non-empty cell on one side: each visited from its first non-empty cell.
    std::vector<std::uint32_t> busy;  // non-empty cells, ascending
    for (std::size_t c = 0; c < empty_cell.size(); ++c)
      if (!empty_cell[c]) busy.push_back(static_cast<std::uint32_t>(c));
    std::vector<std::uint32_t> time_cells = busy;  // cells non-empty in this pair or the previous
    if (have_prev)
      for (const std::uint32_t c : prev_busy)
        if (empty_cell[c]) time_cells.push_back(c);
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
              if (ia != c && !empty_cell[ia]) continue;  // visited from a
              const int sa = signs[ia], sb = signs[ib];
              if (sa == 0 || sb == 0) continue;
              visit(FaceJob{face_key(codes[ia], codes[ib], a.corr, sa * sb), a.a + sbase, a.b + sbase});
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
            const int sa = prev_signs[ci], sb = signs[ci];
            if (sa == 0 || sb == 0) continue;
            visit(FaceJob{face_key(prev_codes[ci], codes[ci], 0, sa * sb), c + sbase - cells, c + sbase});
          }
        });
      }
    });
    for (const Tally& p : face_parts) pair_tally.merge(p);
    run_misses(misses, pair_tally);
    total.merge(pair_tally);
    if (!last_pair) {
      prev_codes = codes;
      prev_signs = std::move(signs);
      prev_busy = std::move(busy);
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
                           std::span<const double> v0, std::span<const double> v1) {
  impl_->add(k, local, first_simplex, v0, v1);
}

ConsistencyCheck FacetCertificate::finish(FacetCounts& counts) const { return impl_->finish(counts); }

}  // namespace tviv::detail
