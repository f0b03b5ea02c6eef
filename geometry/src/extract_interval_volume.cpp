// 4D interval volume extraction over spatial cell x [t_k, t_k+1] (see extract.hpp).
#include <tbb/parallel_for.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <numeric>
#include <limits>
#include <unordered_set>

#include "tviv/core/error.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/orientation_predicates.hpp"
#include "tviv/geometry/table_entry.hpp"

namespace tviv {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr std::array<std::uint64_t, 17> kPow3 = [] {
  std::array<std::uint64_t, 17> p{};
  p[0] = 1;
  for (int i = 1; i < 17; ++i) p[i] = p[i - 1] * 3;
  return p;
}();

void node_digits(std::span<const double> values, double alpha, double beta,
                 std::vector<std::uint8_t>& d) {
  d.resize(values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    d[i] = static_cast<std::uint8_t>(interval_digit(values[i], alpha, beta));
}

// Everything one step pair needs, read-only during the parallel pass.
struct StepPair {
  const Grid* grid = nullptr;
  CellKind kind = CellKind::Hexahedron;
  std::int64_t node_count = 0;
  std::size_t k = 0;  // global index of the earlier step
  double t0 = 0, t1 = 0;
  std::span<const double> f0, f1;
  std::vector<std::uint8_t> d0, d1;
  const IntervalTable* table = nullptr;
  const Polytope* polytope = nullptr;
  double alpha = 0, beta = 0;
  // Spatial node positions (cached: node_position visits the grid variant).
  std::vector<Vec3> node_points;
  int handedness = 1;  // grid_handedness(*grid): how every hexahedral cell is listed
  bool curvilinear = false;
  std::span<const std::int64_t> cells;  // ExtractOptions::cells (empty: every cell)
  std::int64_t grid_cells = 0;           // cell_count(*grid)
  // The cell at position c of the cells visited.
  std::int64_t cell_at(std::int64_t c) const {
    return cells.empty() ? c : cells[static_cast<std::size_t>(c)];
  }
};

struct ChunkBuffer {
  std::vector<VertexKey> keys;
  std::vector<std::array<double, 4>> points;
  std::vector<double> values;
  std::vector<std::array<std::uint32_t, 5>> simplices;
  std::vector<std::uint64_t> simplex_cell;
  std::vector<std::uint64_t> codes;  // distinct codes, when counted
  std::uint64_t trivial = 0, crossed = 0, flipped = 0, folded = 0, degenerate = 0;
  double scan = 0, lookup = 0, emit = 0;
  // Emptied for the next pair; the arrays keep their capacity (ChunkBuffers live through the
  // stream: see extract_interval_volume_streaming).
  void reset() {
    keys.clear();
    points.clear();
    values.clear();
    simplices.clear();
    simplex_cell.clear();
    codes.clear();
    trivial = crossed = flipped = folded = degenerate = 0;
    scan = lookup = emit = 0;
  }
};

// Vertex key -> index, open addressing (linear probing) in one array that is reused: emptied by
// a new stamp, not freed, so a stream's chunks and pairs neither allocate a node per key nor
// map a fresh table. Only looked up and listed; what it holds, not its slot order, reaches the
// output (VertexKeyHash's mixing spreads the keys over the low bits).
class VertexKeyIndex {
 public:
  // Empties the table, with room for `n` keys at a load of at most three quarters.
  void reset(std::size_t n) {
    std::size_t capacity = 16;
    while (capacity < n + n / 3 + 1) capacity *= 2;
    if (capacity > slots_.size()) {
      slots_.assign(capacity, Slot{});
      stamp_ = 0;
    } else if (stamp_ == std::numeric_limits<std::uint32_t>::max()) {
      for (Slot& slot : slots_) slot.stamp = 0;
      stamp_ = 0;
    }
    ++stamp_;
    mask_ = slots_.size() - 1;
    size_ = 0;
    limit_ = slots_.size() / 4 * 3;
  }
  // The index stored under `key`, or `value` stored now (second: inserted).
  std::pair<std::uint32_t, bool> try_emplace(const VertexKey& key, std::uint32_t value) {
    if (size_ >= limit_) grow();
    for (std::size_t i = VertexKeyHash{}(key) & mask_;; i = (i + 1) & mask_) {
      Slot& slot = slots_[i];
      if (slot.stamp != stamp_) {
        slot = Slot{key, value, stamp_};
        ++size_;
        return {value, true};
      }
      if (slot.key == key) return {slot.value, false};
    }
  }
  template <class F>
  void for_each(const F& f) const {
    for (const Slot& slot : slots_)
      if (slot.stamp == stamp_) f(slot.key, slot.value);
  }
  std::size_t size() const { return size_; }

 private:
  struct Slot {
    VertexKey key;
    std::uint32_t value = 0;
    std::uint32_t stamp = 0;  // occupied when equal to the table's stamp
  };
  void grow() {  // only when reset() was told too few keys
    std::vector<Slot> old;
    old.swap(slots_);
    const std::uint32_t old_stamp = stamp_;
    slots_.assign(old.size() * 2, Slot{});
    stamp_ = 1;
    mask_ = slots_.size() - 1;
    size_ = 0;
    limit_ = slots_.size() / 4 * 3;
    for (const Slot& slot : old)
      if (slot.stamp == old_stamp) try_emplace(slot.key, slot.value);
  }
  std::vector<Slot> slots_;
  std::uint32_t stamp_ = 0;
  std::size_t mask_ = 0, size_ = 0, limit_ = 0;
};

// A task's working arrays for one chunk of cells, kept per thread through the stream (their
// contents never outlive a chunk, so which thread ran a chunk does not show in the output).
struct ChunkScratch {
  std::vector<std::array<std::int64_t, 8>> nodes;
  std::vector<std::uint64_t> codes;
  std::vector<const TableEntry*> entries;
  std::vector<std::shared_ptr<const TableEntry>> held;  // keeps `entries` alive for the chunk
  VertexKeyIndex local;
};

int cell_vertices(CellKind kind) { return kind == CellKind::Hexahedron ? 8 : 4; }

// Sign of a hexahedral cell's trilinear map at its centre: det of the averaged edge vectors
// along the three axes, exactly for those (rounded) vectors. Only a vote on which way the grid
// is listed (grid_handedness) and a count of folded cells; no simplex is decided by it.
int hexahedron_centre_sign(const std::vector<Vec3>& pts, const std::array<std::int64_t, 8>& nodes) {
  Vec3 e[3] = {};
  for (int axis = 0; axis < 3; ++axis)
    for (int v = 0; v < 8; ++v)
      if (!(v >> axis & 1))
        for (int c = 0; c < 3; ++c)
          e[axis][c] += pts[static_cast<std::size_t>(nodes[v | 1 << axis])][c] -
                        pts[static_cast<std::size_t>(nodes[v])][c];
  return orient3d(Vec3{0, 0, 0}, e[0], e[1], e[2]);
}

// The table's tetrahedron (origin, 2e0, 2e1, 2e2) is positive, so a tet's own orientation is
// orient3d of its (reordered) nodes.
int tetrahedron_orientation(const std::vector<Vec3>& pts, const std::array<std::int64_t, 8>& n) {
  auto P = [&](int v) -> const Vec3& { return pts[static_cast<std::size_t>(n[v])]; };
  return orient3d(P(0), P(1), P(2), P(3));
}

class StepPairExtractor {
 public:
  explicit StepPairExtractor(const StepPair& sp) : sp_(sp) {
    const Polytope& poly = *sp.polytope;
    edge_count_ = poly.edge_count();
    vertex_count_ = poly.vertex_count();
  }

  void run_chunk(std::int64_t first, std::int64_t last, ChunkBuffer& out, ChunkScratch& scratch,
                 bool count_codes) const {
    const int nv = cell_vertices(sp_.kind);         // spatial vertices per cell
    const int tv = 2 * nv;                          // table vertices
    const std::int64_t n = last - first;
    out.reset();
    auto& nodes = scratch.nodes;
    auto& codes = scratch.codes;
    nodes.resize(static_cast<std::size_t>(n));  // every element written below
    codes.resize(static_cast<std::size_t>(n));

    auto t_scan = Clock::now();
    std::array<std::int64_t, 8> raw{};
    for (std::int64_t c = first; c < last; ++c) {
      auto& nd = nodes[static_cast<std::size_t>(c - first)];
      cell_nodes(*sp_.grid, sp_.cell_at(c),
                 std::span<std::int64_t>(raw.data(), static_cast<std::size_t>(nv)));
      if (sp_.kind == CellKind::Tetrahedron) {
        const auto order = prism_local_order(std::span<const std::int64_t>(raw.data(), 4));
        std::copy(order.begin(), order.end(), nd.begin());
      } else {
        nd = raw;
      }
      std::uint64_t code = 0;
      for (int v = 0; v < nv; ++v) {
        code += sp_.d0[static_cast<std::size_t>(nd[v])] * kPow3[v];
        code += sp_.d1[static_cast<std::size_t>(nd[v])] * kPow3[v + nv];
      }
      codes[static_cast<std::size_t>(c - first)] = code;
    }
    out.scan += seconds_since(t_scan);

    auto t_lookup = Clock::now();
    auto& entries = scratch.entries;
    entries.assign(static_cast<std::size_t>(n), nullptr);
    scratch.held.clear();
    std::uint64_t last_code = ~std::uint64_t{0};
    const TableEntry* last_entry = nullptr;
    for (std::int64_t i = 0; i < n; ++i) {
      const std::uint64_t code = codes[static_cast<std::size_t>(i)];
      if (is_trivial_case(code, tv)) {
        ++out.trivial;
        continue;
      }
      ++out.crossed;
      if (code != last_code) {  // runs of one case (all inside, mostly) skip the shared lookup
        scratch.held.push_back(sp_.table->entry(code));
        last_entry = scratch.held.back().get();
        last_code = code;
      }
      entries[static_cast<std::size_t>(i)] = last_entry;
      if (count_codes) out.codes.push_back(code);
    }
    out.lookup += seconds_since(t_lookup);

    auto t_emit = Clock::now();
    auto& local = scratch.local;
    local.reset(static_cast<std::size_t>(n) * 2);  // grows if a chunk has more keys
    std::array<std::uint32_t, 96> code_index{};
    std::array<SpaceTimeNode, 16> st{};
    const int code_count = 2 * edge_count_ + vertex_count_;
    for (std::int64_t i = 0; i < n; ++i) {
      const TableEntry* entry = entries[static_cast<std::size_t>(i)];
      if (!entry || entry->vertices.empty()) continue;
      const auto& nd = nodes[static_cast<std::size_t>(i)];
      for (int v = 0; v < tv; ++v)
        st[v] = space_time_node(nd[v % nv], sp_.k + static_cast<std::size_t>(v / nv),
                                sp_.node_count);
      // Hexahedra: one listing for the whole grid, so a folded cell (centre Jacobian against
      // the grid's handedness) gives negative simplices that cancel the volume it overlaps
      // (signed-volume policy, DESIGN.md section 1). Tetrahedra: each by its own orientation,
      // since prism_local_order reorders its nodes.
      int sign;
      if (sp_.kind == CellKind::Hexahedron) {
        sign = sp_.handedness;
        if (sp_.curvilinear) {
          const int own = hexahedron_centre_sign(sp_.node_points, nd);
          if (own == 0) ++out.degenerate;
          if (own == -sign) ++out.folded;
        }
      } else {
        sign = tetrahedron_orientation(sp_.node_points, nd);
        if (sign == 0) ++out.degenerate;
      }
      if (sign < 0) ++out.flipped;
      std::fill(code_index.begin(), code_index.begin() + code_count, ~std::uint32_t{0});
      const std::uint64_t cell_id =
          static_cast<std::uint64_t>(sp_.cell_at(first + i)) +
          static_cast<std::uint64_t>(sp_.k) * static_cast<std::uint64_t>(sp_.grid_cells);
      const std::size_t per = 5;
      for (std::size_t s = 0; s + per <= entry->vertices.size(); s += per) {
        std::array<std::uint32_t, 5> simplex{};
        for (std::size_t j = 0; j < per; ++j) {
          const int code = entry->vertices[s + j];
          std::uint32_t& idx = code_index[static_cast<std::size_t>(code)];
          if (idx == ~std::uint32_t{0}) {
            const VertexKey key = iso_vertex_key(*sp_.polytope, code, st);
            const auto [at, inserted] =
                local.try_emplace(key, static_cast<std::uint32_t>(out.keys.size()));
            if (inserted) {
              out.keys.push_back(key);
              add_point(key, out);
            }
            idx = at;
          }
          simplex[j] = idx;
        }
        if (sign < 0) std::swap(simplex[3], simplex[4]);
        out.simplices.push_back(simplex);
        out.simplex_cell.push_back(cell_id);
      }
    }
    scratch.held.clear();
    out.emit += seconds_since(t_emit);
  }

 private:
  void space_time_point(SpaceTimeNode id, std::array<double, 4>& p, double& f) const {
    const auto n = static_cast<std::int64_t>(id % static_cast<SpaceTimeNode>(sp_.node_count));
    const std::size_t k = static_cast<std::size_t>(id / static_cast<SpaceTimeNode>(sp_.node_count));
    const Vec3& x = sp_.node_points[static_cast<std::size_t>(n)];
    const bool later = k != sp_.k;
    p = {x[0], x[1], x[2], later ? sp_.t1 : sp_.t0};
    f = later ? sp_.f1[static_cast<std::size_t>(n)] : sp_.f0[static_cast<std::size_t>(n)];
  }

  void add_point(const VertexKey& key, ChunkBuffer& out) const {
    std::array<double, 4> pa, pb;
    double fa, fb;
    space_time_point(key.a, pa, fa);
    if (key.is_node()) {
      out.points.push_back(pa);
      out.values.push_back(fa);
      return;
    }
    space_time_point(key.b, pb, fb);
    const double iso = key.level ? sp_.beta : sp_.alpha;
    const double s = edge_parameter(fa, fb, iso);
    std::array<double, 4> p;
    for (int c = 0; c < 4; ++c) p[c] = pa[c] == pb[c] ? pa[c] : pa[c] + s * (pb[c] - pa[c]);
    out.points.push_back(p);
    out.values.push_back(iso);
  }

  const StepPair& sp_;
  int edge_count_ = 0, vertex_count_ = 0;
};

}  // namespace

int grid_handedness(const Grid& grid) {
  const auto* cg = std::get_if<CurvilinearGrid>(&grid);
  if (!cg) return 1;  // regular: positive spacing (check_grid); tetrahedral: not used
  const std::int64_t cells = cell_count(grid);
  // Votes counted per block and summed: an integer, the same at any thread count.
  const std::int64_t balance = tbb::parallel_reduce(
      tbb::blocked_range<std::int64_t>(0, cells, 4096), std::int64_t{0},
      [&](const tbb::blocked_range<std::int64_t>& r, std::int64_t acc) {
        std::array<std::int64_t, 8> nd{};
        for (std::int64_t c = r.begin(); c < r.end(); ++c) {
          cell_nodes(grid, c, std::span<std::int64_t>(nd.data(), 8));
          acc += hexahedron_centre_sign(cg->points, nd);
        }
        return acc;
      },
      std::plus<>());
  return balance < 0 ? -1 : 1;
}

std::uint64_t interval_case_code(std::span<const double> values, double alpha, double beta) {
  std::uint64_t code = 0;
  for (std::size_t v = 0; v < values.size(); ++v)
    code += static_cast<std::uint64_t>(interval_digit(values[v], alpha, beta)) * kPow3.at(v);
  return code;
}

bool is_trivial_case(std::uint64_t code, int vertex_count) {
  // all digits 2: sum 2 * 3^v = 3^n - 1
  return code == 0 || code == kPow3.at(static_cast<std::size_t>(vertex_count)) - 1;
}

VertexKey iso_vertex_key(const Polytope& polytope, int code, std::span<const SpaceTimeNode> st) {
  const int two_e = 2 * polytope.edge_count();
  if (code >= two_e) {
    const SpaceTimeNode n = st[static_cast<std::size_t>(code - two_e)];
    return VertexKey{n, n, 0};
  }
  const auto& e = polytope.edges[static_cast<std::size_t>(code / 2)];
  SpaceTimeNode a = st[static_cast<std::size_t>(e[0])], b = st[static_cast<std::size_t>(e[1])];
  if (b < a) std::swap(a, b);
  return VertexKey{a, b, static_cast<std::uint8_t>(code % 2)};
}

std::array<std::int64_t, 4> prism_local_order(std::span<const std::int64_t> tet_nodes) {
  std::array<std::int64_t, 4> sorted{tet_nodes[0], tet_nodes[1], tet_nodes[2], tet_nodes[3]};
  std::sort(sorted.begin(), sorted.end());
  return sorted;
}

std::vector<std::uint64_t> scan_case_codes(const Grid& grid, std::span<const double> values0,
                                           std::span<const double> values1, double alpha,
                                           double beta, bool parallel) {
  std::vector<std::uint8_t> d0, d1;
  node_digits(values0, alpha, beta, d0);
  node_digits(values1, alpha, beta, d1);
  const CellKind kind = cell_kind(grid);
  const int nv = cell_vertices(kind);
  const std::int64_t cells = cell_count(grid);
  std::vector<std::uint64_t> codes(static_cast<std::size_t>(cells));
  auto body = [&](std::int64_t lo, std::int64_t hi) {
    std::array<std::int64_t, 8> raw{};
    for (std::int64_t c = lo; c < hi; ++c) {
      cell_nodes(grid, c, std::span<std::int64_t>(raw.data(), static_cast<std::size_t>(nv)));
      if (kind == CellKind::Tetrahedron) {
        const auto o = prism_local_order(std::span<const std::int64_t>(raw.data(), 4));
        std::copy(o.begin(), o.end(), raw.begin());
      }
      std::uint64_t code = 0;
      for (int v = 0; v < nv; ++v)
        code += d0[static_cast<std::size_t>(raw[v])] * kPow3[v] +
                d1[static_cast<std::size_t>(raw[v])] * kPow3[v + nv];
      codes[static_cast<std::size_t>(c)] = code;
    }
  };
  if (parallel)
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, cells, 4096),
                      [&](const auto& r) { body(r.begin(), r.end()); });
  else
    body(0, cells);
  return codes;
}

void check_extract_options(const TimeSeries& series, const ExtractOptions& o) {
  if (std::isnan(o.alpha) || std::isnan(o.beta) || !std::isfinite(o.alpha) ||
      !std::isfinite(o.beta))
    throw InputError("", "--alpha/--beta", "isovalues must be finite numbers");
  if (o.alpha > o.beta)
    throw InputError("", "--alpha/--beta",
                     "alpha (" + std::to_string(o.alpha) + ") must not exceed beta (" +
                         std::to_string(o.beta) + ")");
  const std::size_t steps = series.step_count();
  const std::size_t last = o.last_step == std::numeric_limits<std::size_t>::max()
                               ? (steps == 0 ? 0 : steps - 1)
                               : o.last_step;
  if (steps < 2 || o.first_step >= last || last >= steps)
    throw InputError(series.step_count() ? series.step(0).source : "", "--steps",
                     "step range " + std::to_string(o.first_step) + ":" + std::to_string(last) +
                         " needs two or more steps inside the series of " +
                         std::to_string(steps) + " steps");
}

void extract_interval_volume_streaming(const TimeSeries& series, const ExtractTables& tables,
                                       const ExtractOptions& options, const ExtractSink& sink,
                                       ExtractStats* stats_out) {
  const auto wall = Clock::now();
  check_extract_options(series, options);
  const Grid& grid = series.grid();
  const CellKind kind = cell_kind(grid);
  const IntervalTable* table = kind == CellKind::Hexahedron ? tables.cube4 : tables.prism;
  if (!table)
    throw InputError("", "tables",
                     kind == CellKind::Hexahedron ? "no 4-cube interval table given"
                                                  : "no prism interval table given");
  const int table_vertices = 2 * cell_vertices(kind);
  if (table->polytope().vertex_count() != table_vertices || table->polytope().dim != 4)
    throw InputError("", "tables", "the interval table's polytope does not match the cells");
  const std::size_t last = options.last_step == std::numeric_limits<std::size_t>::max()
                               ? series.step_count() - 1
                               : options.last_step;
  ExtractStats st;
  const TableStats before = table->stats();

  StepPair sp;
  sp.grid = &grid;
  sp.kind = kind;
  sp.node_count = node_count(grid);
  sp.table = table;
  sp.polytope = &table->polytope();
  sp.alpha = options.alpha;
  sp.beta = options.beta;
  // Positions relative to the grid's origin (meshes.hpp); an exact translation of the nodes on
  // curvilinear and tetrahedral grids (grid.hpp), so the orientation decisions below are those
  // of the absolute positions.
  const Vec3 origin = position_origin(grid);
  sp.node_points.resize(static_cast<std::size_t>(sp.node_count));
  for (std::int64_t i = 0; i < sp.node_count; ++i)
    sp.node_points[static_cast<std::size_t>(i)] = relative_node_position(grid, i, origin);
  sp.curvilinear = std::holds_alternative<CurvilinearGrid>(grid);
  sp.handedness = grid_handedness(grid);
  sp.grid_cells = cell_count(grid);
  sp.cells = options.cells;
  for (std::size_t i = 0; i < options.cells.size(); ++i)
    if (options.cells[i] < 0 || options.cells[i] >= sp.grid_cells ||
        (i > 0 && options.cells[i] <= options.cells[i - 1]))
      throw InputError("", "cells",
                       "cell subset entry " + std::to_string(i) + " (" +
                           std::to_string(options.cells[i]) +
                           ") is not strictly ascending inside the grid's " +
                           std::to_string(sp.grid_cells) + " cells");

  // Positions visited: every cell, or the subset's.
  const std::int64_t cells =
      options.cells.empty() ? sp.grid_cells : static_cast<std::int64_t>(options.cells.size());
  const std::int64_t chunk = std::max<std::int64_t>(1, options.chunk_cells);
  const std::int64_t chunks = (cells + chunk - 1) / chunk;
  std::unordered_set<std::uint64_t> distinct;

  auto t_load = Clock::now();
  std::vector<double> f0 = series.values(options.first_step), f1;
  st.load_seconds += seconds_since(t_load);
  // Keys of the previous pair that lie on its later step: shared with the next pair. This map,
  // the two steps' values and one pair's piece are all that is held between pairs, so memory
  // does not grow with the number of steps (the sink decides what it keeps).
  std::vector<std::pair<VertexKey, std::uint32_t>> shared;
  VertexKeyIndex index;
  std::uint64_t point_total = 0, simplex_total = 0;
  ExtractedPiece piece;
  // Every pair's chunks reuse these (cleared, capacity kept) instead of growing fresh arrays per
  // chunk and pair: with large blocks mapped (keep_large_blocks_out_of_the_heap) each fresh one
  // is an mmap, page faults and an munmap; reused, the capacity is mapped once.
  std::vector<ChunkBuffer> buffers(static_cast<std::size_t>(chunks));
  tbb::enumerable_thread_specific<ChunkScratch> scratch;
  std::vector<std::uint32_t> map;
  node_digits(f0, options.alpha, options.beta, sp.d1);  // moved to d0 below
  for (std::size_t k = options.first_step; k < last; ++k) {
    t_load = Clock::now();
    f1 = series.values(k + 1);
    st.load_seconds += seconds_since(t_load);
    sp.k = k;
    sp.t0 = series.time(k);
    sp.t1 = series.time(k + 1);
    sp.f0 = f0;
    sp.f1 = f1;
    std::swap(sp.d0, sp.d1);  // step k's digits, from the pair before (or the first step)
    node_digits(f1, options.alpha, options.beta, sp.d1);
    StepPairExtractor extractor(sp);
    auto run = [&](std::int64_t c) {
      extractor.run_chunk(c * chunk, std::min(cells, (c + 1) * chunk),
                          buffers[static_cast<std::size_t>(c)], scratch.local(),
                          options.count_distinct_cases);
    };
    if (options.parallel)
      tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, chunks, 1), [&](const auto& r) {
        for (std::int64_t c = r.begin(); c < r.end(); ++c) run(c);
      });
    else
      for (std::int64_t c = 0; c < chunks; ++c) run(c);

    const auto t_merge = Clock::now();
    std::size_t local_keys = 0, simplices = 0;
    for (const ChunkBuffer& b : buffers) {
      local_keys += b.keys.size();
      simplices += b.simplices.size();
    }
    index.reset(shared.size() + local_keys);  // no growing while merging
    for (const auto& [key, idx] : shared) index.try_emplace(key, idx);  // the earlier pair's
    shared.clear();
    SimplexMesh4& m = piece.mesh;
    m.origin = origin;
    // Cleared, not replaced: the buffers keep the largest pair's capacity, so a long series does
    // not free and re-allocate them every pair (which fragments the heap; see extract.hpp).
    m.points.clear();
    m.keys.clear();
    m.values.clear();
    m.simplices.clear();
    m.simplex_cell.clear();
    m.points.reserve(local_keys);
    m.keys.reserve(local_keys);
    m.values.reserve(local_keys);
    m.simplices.reserve(simplices);
    m.simplex_cell.reserve(simplices);
    piece.step = k;
    piece.first_point = point_total;
    const SpaceTimeNode later_first = space_time_node(0, k + 1, sp.node_count);
    for (ChunkBuffer& b : buffers) {
      map.resize(b.keys.size());
      for (std::size_t i = 0; i < b.keys.size(); ++i) {
        const std::uint64_t next = point_total + m.points.size();
        if (next > std::numeric_limits<std::uint32_t>::max())
          throw InputError("", "output", "more than 2^32 output vertices");
        const auto [at, inserted] = index.try_emplace(b.keys[i], static_cast<std::uint32_t>(next));
        if (inserted) {
          m.points.push_back(b.points[i]);
          m.keys.push_back(b.keys[i]);
          m.values.push_back(b.values[i]);
        }
        map[i] = at;
      }
      for (const auto& s : b.simplices)
        m.simplices.push_back({map[s[0]], map[s[1]], map[s[2]], map[s[3]], map[s[4]]});
      m.simplex_cell.insert(m.simplex_cell.end(), b.simplex_cell.begin(), b.simplex_cell.end());
      st.cells_trivial += b.trivial;
      st.cells_crossed += b.crossed;
      st.cells_flipped += b.flipped;
      st.cells_folded += b.folded;
      st.cells_degenerate += b.degenerate;
      st.scan_seconds += b.scan;
      st.lookup_seconds += b.lookup;
      st.emit_seconds += b.emit;
      if (options.count_distinct_cases) distinct.insert(b.codes.begin(), b.codes.end());
    }
    index.for_each([&](const VertexKey& key, std::uint32_t idx) {
      if (key.a >= later_first) shared.emplace_back(key, idx);
    });
    st.merge_seconds += seconds_since(t_merge);
    st.cells_visited += static_cast<std::uint64_t>(cells);
    ++st.step_pairs;
    point_total += m.points.size();
    simplex_total += m.simplices.size();
    piece.values0 = f0;
    piece.values1 = f1;
    sink(piece);
    f0 = std::move(f1);
  }
  const TableStats after = table->stats();
  st.lookups = after.lookups - before.lookups;
  st.hits = after.hits - before.hits;
  st.misses = after.misses - before.misses;
  st.miss_seconds = after.miss_seconds - before.miss_seconds;
  st.simplices = simplex_total;
  st.vertices = point_total;
  st.distinct_cases = distinct.size();
  st.total_seconds = seconds_since(wall);
  if (stats_out) *stats_out = st;
}

void append_piece(SimplexMesh4& mesh, const ExtractedPiece& piece) {
  const SimplexMesh4& m = piece.mesh;
  if (mesh.points.empty()) mesh.origin = m.origin;
  mesh.points.insert(mesh.points.end(), m.points.begin(), m.points.end());
  mesh.keys.insert(mesh.keys.end(), m.keys.begin(), m.keys.end());
  mesh.values.insert(mesh.values.end(), m.values.begin(), m.values.end());
  mesh.simplices.insert(mesh.simplices.end(), m.simplices.begin(), m.simplices.end());
  mesh.simplex_cell.insert(mesh.simplex_cell.end(), m.simplex_cell.begin(), m.simplex_cell.end());
}

SimplexMesh4 extract_interval_volume(const TimeSeries& series, const ExtractTables& tables,
                                     const ExtractOptions& options, ExtractStats* stats_out) {
  SimplexMesh4 mesh;
  extract_interval_volume_streaming(
      series, tables, options, [&](const ExtractedPiece& piece) { append_piece(mesh, piece); },
      stats_out);
  return mesh;
}

double simplex_volume4(const std::array<double, 4>& p0, const std::array<double, 4>& p1,
                       const std::array<double, 4>& p2, const std::array<double, 4>& p3,
                       const std::array<double, 4>& p4) {
  double m[4][4];
  const std::array<double, 4>* q[4] = {&p1, &p2, &p3, &p4};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[r][c] = (*q[r])[c] - p0[c];
  // Laplace expansion along the first row with 2x2 minors of the last two rows.
  const double s01 = m[2][0] * m[3][1] - m[2][1] * m[3][0];
  const double s02 = m[2][0] * m[3][2] - m[2][2] * m[3][0];
  const double s03 = m[2][0] * m[3][3] - m[2][3] * m[3][0];
  const double s12 = m[2][1] * m[3][2] - m[2][2] * m[3][1];
  const double s13 = m[2][1] * m[3][3] - m[2][3] * m[3][1];
  const double s23 = m[2][2] * m[3][3] - m[2][3] * m[3][2];
  const double c0 = m[1][1] * s23 - m[1][2] * s13 + m[1][3] * s12;
  const double c1 = m[1][0] * s23 - m[1][2] * s03 + m[1][3] * s02;
  const double c2 = m[1][0] * s13 - m[1][1] * s03 + m[1][3] * s01;
  const double c3 = m[1][0] * s12 - m[1][1] * s02 + m[1][2] * s01;
  const double det = m[0][0] * c0 - m[0][1] * c1 + m[0][2] * c2 - m[0][3] * c3;
  return det / 24.0;
}

double total_volume4(const SimplexMesh4& mesh) {
  double sum = 0;
  for (const auto& s : mesh.simplices)
    sum += simplex_volume4(mesh.points[s[0]], mesh.points[s[1]], mesh.points[s[2]],
                           mesh.points[s[3]], mesh.points[s[4]]);
  return sum;
}

double tet_volume3(const std::array<double, 3>& p0, const std::array<double, 3>& p1,
                   const std::array<double, 3>& p2, const std::array<double, 3>& p3) {
  const double a[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
  const double b[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
  const double c[3] = {p3[0] - p0[0], p3[1] - p0[1], p3[2] - p0[2]};
  return (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
          a[2] * (b[0] * c[1] - b[1] * c[0])) /
         6.0;
}

double total_volume3(const TetMesh3& mesh) {
  double sum = 0;
  for (const auto& t : mesh.tets)
    sum += tet_volume3(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]);
  return sum;
}

}  // namespace tviv
