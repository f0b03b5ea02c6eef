// Spatial blocks: the split, one block's extraction and the join (spatial_blocks.hpp).
#include "tviv/geometry/spatial_blocks.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "tviv/core/error.hpp"

namespace tviv {

namespace {

std::vector<int> prime_factors_descending(int n) {
  std::vector<int> f;
  for (int p = 2; static_cast<std::int64_t>(p) * p <= n; ++p)
    while (n % p == 0) {
      f.push_back(p);
      n /= p;
    }
  if (n > 1) f.push_back(n);
  std::sort(f.rbegin(), f.rend());
  return f;
}

Index3 structured_cells(const Grid& grid) {
  const Index3 d = grid_dims(grid);
  return {d[0] - 1, d[1] - 1, d[2] - 1};
}

void check_block_count(int block_count) {
  if (block_count < 1)
    throw InputError("", "--blocks",
                     "the block count must be 1 or more, not " + std::to_string(block_count));
}

// Seam nodes of every block: the nodes its cells share with another block's cells.
void fill_seam_nodes(const Grid& grid, BlockDecomposition& d) {
  const CellKind kind = cell_kind(grid);
  const int nv = cell_vertex_count(kind);
  std::vector<int> owner(static_cast<std::size_t>(d.grid_nodes), -1);
  std::vector<std::uint8_t> shared(static_cast<std::size_t>(d.grid_nodes), 0);
  std::array<std::int64_t, 8> nd{};
  for (const SpatialBlock& b : d.blocks)
    for (std::int64_t c : b.cells) {
      cell_nodes(grid, c, std::span<std::int64_t>(nd.data(), static_cast<std::size_t>(nv)));
      for (int v = 0; v < nv; ++v) {
        int& o = owner[static_cast<std::size_t>(nd[v])];
        if (o < 0) o = b.index;
        else if (o != b.index) shared[static_cast<std::size_t>(nd[v])] = 1;
      }
    }
  for (SpatialBlock& b : d.blocks) {
    std::vector<std::int64_t>& s = b.seam_nodes;
    for (std::int64_t c : b.cells) {
      cell_nodes(grid, c, std::span<std::int64_t>(nd.data(), static_cast<std::size_t>(nv)));
      for (int v = 0; v < nv; ++v)
        if (shared[static_cast<std::size_t>(nd[v])]) s.push_back(nd[v]);
    }
    std::sort(s.begin(), s.end());
    s.erase(std::unique(s.begin(), s.end()), s.end());
  }
}

BlockDecomposition split_structured(const Grid& grid, const std::array<int, 3>& parts) {
  const Index3 cells = structured_cells(grid);
  for (int a = 0; a < 3; ++a)
    if (parts[a] < 1 || parts[a] > cells[a])
      throw InputError("", "--blocks",
                       "axis " + std::to_string(a) + " has " + std::to_string(cells[a]) +
                           " cells and cannot be split into " + std::to_string(parts[a]) +
                           " blocks");
  BlockDecomposition d;
  d.grid_kind = grid_kind(grid);
  d.parts = parts;
  d.grid_nodes = node_count(grid);
  d.grid_cells = cell_count(grid);
  auto bound = [&](int a, std::int64_t q) { return q * cells[a] / parts[a]; };
  for (int z = 0; z < parts[2]; ++z)
    for (int y = 0; y < parts[1]; ++y)
      for (int x = 0; x < parts[0]; ++x) {
        SpatialBlock b;
        b.index = static_cast<int>(d.blocks.size());
        b.coords = {x, y, z};
        const std::array<int, 3> q{x, y, z};
        for (int a = 0; a < 3; ++a) {
          b.cell_lo[a] = bound(a, q[a]);
          b.cell_hi[a] = bound(a, q[a] + 1);
        }
        // Cell id = i + cx (j + cy k), so x-fastest loops give ascending ids.
        for (std::int64_t k = b.cell_lo[2]; k < b.cell_hi[2]; ++k)
          for (std::int64_t j = b.cell_lo[1]; j < b.cell_hi[1]; ++j)
            for (std::int64_t i = b.cell_lo[0]; i < b.cell_hi[0]; ++i)
              b.cells.push_back(i + cells[0] * (j + cells[1] * k));
        d.blocks.push_back(std::move(b));
      }
  fill_seam_nodes(grid, d);
  return d;
}

BlockDecomposition split_tetrahedra(const TetrahedralGrid& tg, const Grid& grid, int block_count) {
  const std::int64_t tets = static_cast<std::int64_t>(tg.tets.size());
  if (block_count > tets)
    throw InputError("", "--blocks",
                     "the grid has " + std::to_string(tets) + " tetrahedra and cannot be split into " +
                         std::to_string(block_count) + " blocks");
  BlockDecomposition d;
  d.grid_kind = GridKind::Tetrahedral;
  d.parts = {block_count, 1, 1};
  d.grid_nodes = node_count(grid);
  d.grid_cells = tets;
  const auto bounds = grid_bounds(grid);
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (bounds[1][a] - bounds[0][a] > bounds[1][axis] - bounds[0][axis]) axis = a;
  d.axis = axis;
  // The sum of four coordinates, in double: a function of the grid alone (fixed order), which
  // is all the rule needs; the split's correctness does not depend on it.
  std::vector<double> key(static_cast<std::size_t>(tets));
  for (std::int64_t t = 0; t < tets; ++t) {
    const auto& n = tg.tets[static_cast<std::size_t>(t)];
    double s = 0;
    for (int v = 0; v < 4; ++v) s += tg.points[static_cast<std::size_t>(n[v])][axis];
    key[static_cast<std::size_t>(t)] = s;
  }
  std::vector<std::int64_t> order(static_cast<std::size_t>(tets));
  std::iota(order.begin(), order.end(), std::int64_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::int64_t a, std::int64_t b) {
    return key[static_cast<std::size_t>(a)] < key[static_cast<std::size_t>(b)];
  });
  for (int q = 0; q < block_count; ++q) {
    SpatialBlock b;
    b.index = q;
    b.coords = {q, 0, 0};
    const std::int64_t lo = q * tets / block_count, hi = (q + 1) * tets / block_count;
    b.cells.assign(order.begin() + lo, order.begin() + hi);
    std::sort(b.cells.begin(), b.cells.end());
    d.blocks.push_back(std::move(b));
  }
  fill_seam_nodes(grid, d);
  return d;
}

}  // namespace

int BlockDecomposition::neighbour(int block, int axis, int side) const {
  if (grid_kind == GridKind::Tetrahedral || block < 0 ||
      block >= static_cast<int>(blocks.size()) || axis < 0 || axis > 2)
    return -1;
  std::array<int, 3> c = blocks[static_cast<std::size_t>(block)].coords;
  c[axis] += side < 0 ? -1 : 1;
  if (c[axis] < 0 || c[axis] >= parts[axis]) return -1;
  return c[0] + parts[0] * (c[1] + parts[1] * c[2]);
}

std::array<int, 3> block_parts(const Grid& grid, int block_count) {
  check_block_count(block_count);
  if (cell_kind(grid) == CellKind::Tetrahedron) return {block_count, 1, 1};
  const Index3 cells = structured_cells(grid);
  std::array<int, 3> parts{1, 1, 1};
  for (int p : prime_factors_descending(block_count)) {
    int best = 0;  // most cells per part; compared as cells[a] / parts[a] by cross-multiplying
    for (int a = 1; a < 3; ++a)
      if (cells[a] * parts[best] > cells[best] * parts[a]) best = a;
    parts[best] *= p;
  }
  return parts;
}

BlockDecomposition split_into_blocks(const Grid& grid, int block_count) {
  check_block_count(block_count);
  if (const auto* tg = std::get_if<TetrahedralGrid>(&grid))
    return split_tetrahedra(*tg, grid, block_count);
  return split_structured(grid, block_parts(grid, block_count));
}

BlockDecomposition split_into_blocks(const Grid& grid, const std::array<int, 3>& parts) {
  if (cell_kind(grid) == CellKind::Tetrahedron)
    throw InputError("", "--blocks",
                     "a tetrahedral grid is split by a block count, not parts per axis");
  return split_structured(grid, parts);
}

ExtractOptions block_options(const ExtractOptions& options, const SpatialBlock& block) {
  ExtractOptions o = options;
  o.cells = block.cells;
  return o;
}

SimplexMesh4 extract_block(const TimeSeries& series, const GridTables& tables,
                           const ExtractOptions& options, const SpatialBlock& block,
                           ExtractStats* stats) {
  return extract_interval_volume(series, tables.view(), block_options(options, block), stats);
}

void stream_block_pair_volumes(const TimeSeries& series, const GridTables& tables,
                               const ExtractOptions& options, const SpatialBlock& block,
                               const PairVolumeSink& sink, ExtractStats* stats) {
  stream_pair_volumes(series, tables, block_options(options, block), sink, stats);
}

namespace {

struct SimplexRun {
  const SimplexMesh4* mesh = nullptr;
  std::size_t begin = 0, end = 0;
};

// The join of one pair (BlockJoiner::add), over runs of the blocks' simplices.
void join_pair(std::size_t step, std::span<const SimplexRun> runs, std::int64_t grid_nodes,
               std::uint64_t& point_total,
               std::vector<std::pair<VertexKey, std::uint32_t>>& shared, ExtractedPiece& piece) {
  for (const SimplexRun& r : runs) {
    const SimplexMesh4& m = *r.mesh;
    if (m.keys.size() != m.points.size() || m.values.size() != m.points.size() ||
        m.simplex_cell.size() != m.simplices.size())
      throw std::logic_error("BlockJoiner: a block mesh lacks keys, values or simplex_cell");
  }
  std::unordered_map<VertexKey, std::uint32_t, VertexKeyHash> index(shared.begin(), shared.end());
  SimplexMesh4& out = piece.mesh;
  out = SimplexMesh4{};
  piece.step = step;
  piece.first_point = point_total;
  piece.values0 = {};
  piece.values1 = {};
  bool origin_set = false;
  std::vector<std::size_t> at(runs.size());
  for (std::size_t b = 0; b < runs.size(); ++b) at[b] = runs[b].begin;
  for (;;) {
    // The block whose next simplex has the lowest space-time cell; cells are disjoint.
    std::size_t best = runs.size();
    for (std::size_t b = 0; b < runs.size(); ++b) {
      if (at[b] == runs[b].end) continue;
      if (best == runs.size() ||
          runs[b].mesh->simplex_cell[at[b]] < runs[best].mesh->simplex_cell[at[best]])
        best = b;
      else if (runs[b].mesh->simplex_cell[at[b]] == runs[best].mesh->simplex_cell[at[best]])
        throw std::logic_error("BlockJoiner: space-time cell " +
                               std::to_string(runs[b].mesh->simplex_cell[at[b]]) +
                               " has simplices in two blocks");
    }
    if (best == runs.size()) break;
    const SimplexMesh4& m = *runs[best].mesh;
    if (!origin_set) {
      out.origin = m.origin;
      origin_set = true;
    }
    const std::uint64_t cell = m.simplex_cell[at[best]];
    for (; at[best] < runs[best].end && m.simplex_cell[at[best]] == cell; ++at[best]) {
      const auto& s = m.simplices[at[best]];
      // Points new to the whole are numbered in the block's own first-use order (its point
      // order), not the simplex's listing: the extraction numbers a reversed simplex's points
      // before it swaps two of them. A point new to the whole is new to its block here too
      // (the block's simplices are a subsequence of the whole's), so that order is the whole's.
      std::array<std::uint32_t, 5> fresh{};
      int fresh_count = 0;
      for (int v = 0; v < 5; ++v)
        if (!index.count(m.keys[s[v]])) fresh[fresh_count++] = s[v];
      std::sort(fresh.begin(), fresh.begin() + fresh_count);
      for (int f = 0; f < fresh_count; ++f) {
        const std::uint64_t next = point_total + out.points.size();
        if (next > std::numeric_limits<std::uint32_t>::max())
          throw InputError("", "output", "more than 2^32 output vertices");
        index.emplace(m.keys[fresh[f]], static_cast<std::uint32_t>(next));
        out.points.push_back(m.points[fresh[f]]);
        out.keys.push_back(m.keys[fresh[f]]);
        out.values.push_back(m.values[fresh[f]]);
      }
      std::array<std::uint32_t, 5> g{};
      for (int v = 0; v < 5; ++v) g[v] = index.at(m.keys[s[v]]);
      out.simplices.push_back(g);
      out.simplex_cell.push_back(cell);
    }
  }
  if (!origin_set && !runs.empty()) out.origin = runs.front().mesh->origin;
  // Keys on the later step are the ones the next pair can share (as the extraction keeps them).
  const SpaceTimeNode later_first = space_time_node(0, step + 1, grid_nodes);
  shared.clear();
  for (const auto& [key, idx] : index)
    if (key.a >= later_first) shared.emplace_back(key, idx);
  std::sort(shared.begin(), shared.end());
  point_total += out.points.size();
}

}  // namespace

ExtractedPiece& BlockJoiner::add(std::size_t step,
                                       std::span<const SimplexMesh4* const> blocks) {
  std::vector<SimplexRun> runs;
  runs.reserve(blocks.size());
  for (const SimplexMesh4* m : blocks) runs.push_back({m, 0, m->simplices.size()});
  join_pair(step, runs, grid_nodes_, point_total_, shared_, piece_);
  return piece_;
}

SimplexMesh4 join_block_volumes(std::span<const SimplexMesh4> blocks, std::int64_t grid_nodes,
                                std::int64_t grid_cells) {
  SimplexMesh4 whole;
  if (blocks.empty()) return whole;
  whole.origin = blocks.front().origin;
  const auto cells = static_cast<std::uint64_t>(grid_cells);
  std::size_t first = std::numeric_limits<std::size_t>::max(), last = 0;
  for (const SimplexMesh4& b : blocks) {
    if (b.simplex_cell.size() != b.simplices.size())
      throw std::logic_error("join_block_volumes: a block mesh lacks simplex_cell");
    if (b.simplex_cell.empty()) continue;
    first = std::min<std::size_t>(first, b.simplex_cell.front() / cells);
    last = std::max<std::size_t>(last, b.simplex_cell.back() / cells);
  }
  if (first > last) return whole;
  std::uint64_t point_total = 0;
  std::vector<std::pair<VertexKey, std::uint32_t>> shared;
  ExtractedPiece piece;
  std::vector<std::size_t> at(blocks.size(), 0);
  for (std::size_t step = first; step <= last; ++step) {
    std::vector<SimplexRun> runs;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const SimplexMesh4& m = blocks[b];
      std::size_t end = at[b];
      while (end < m.simplex_cell.size() && m.simplex_cell[end] / cells == step) ++end;
      runs.push_back({&m, at[b], end});
      at[b] = end;
    }
    join_pair(step, runs, grid_nodes, point_total, shared, piece);
    append_piece(whole, piece);
  }
  return whole;
}

}  // namespace tviv
