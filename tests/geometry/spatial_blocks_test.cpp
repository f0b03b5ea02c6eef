// Spatial blocks (geometry/spatial_blocks.hpp): the split covers every cell once with one shared
// layer of nodes, a block's simplices are the whole extraction's for its cells (the same keys,
// points, orientation and cells), and the blocks' pieces join back into the whole volume bit for
// bit, whole-range and pair by pair, on regular, curvilinear (mirrored too) and tetrahedral grids.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "block_fixtures.hpp"
#include "tviv/core/error.hpp"
#include "tviv/geometry/extract_io.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/geometry/spatial_blocks.hpp"

namespace tviv {
namespace {

// The splits every case is run with: block counts (the rule) and parts along each axis.
std::vector<BlockDecomposition> splits(const Grid& grid) {
  std::vector<BlockDecomposition> out;
  for (int b = 1; b <= 4; ++b) out.push_back(split_into_blocks(grid, b));
  if (cell_kind(grid) == CellKind::Hexahedron)
    for (const std::array<int, 3> parts : {std::array<int, 3>{2, 1, 1}, {1, 2, 1}, {1, 1, 3},
                                           {2, 2, 2}})
      out.push_back(split_into_blocks(grid, parts));
  return out;
}

std::string split_name(const BlockDecomposition& d) {
  return std::to_string(d.parts[0]) + "x" + std::to_string(d.parts[1]) + "x" +
         std::to_string(d.parts[2]);
}

// A simplex by its keys: sorted, with the sort's parity (a flipped simplex differs) and its cell.
struct KeySimplex {
  std::array<VertexKey, 5> keys;
  int parity;
  std::uint64_t cell;
  auto operator<=>(const KeySimplex&) const = default;
};
std::vector<KeySimplex> key_simplices(const SimplexMesh4& m) {
  std::vector<KeySimplex> out;
  for (std::size_t s = 0; s < m.simplices.size(); ++s) {
    KeySimplex k{{}, 1, m.simplex_cell[s]};
    for (int v = 0; v < 5; ++v) k.keys[v] = m.keys[m.simplices[s][v]];
    for (int i = 1; i < 5; ++i)
      for (int j = i; j > 0 && k.keys[j] < k.keys[j - 1]; --j) {
        std::swap(k.keys[j], k.keys[j - 1]);
        k.parity = -k.parity;
      }
    out.push_back(k);
  }
  return out;
}

std::vector<double> simplex_volumes(const SimplexMesh4& m) {
  std::vector<double> v;
  for (const auto& s : m.simplices)
    v.push_back(simplex_volume4(m.points[s[0]], m.points[s[1]], m.points[s[2]], m.points[s[3]],
                                m.points[s[4]]));
  return v;
}

TEST(SpatialBlocks, SplitRuleIsTheDocumentedOne) {
  // Cube of 63 cells per axis: 2 halves x, 4 is 2 x 2, 8 is 2 x 2 x 2, 3 cuts x in three.
  const Grid cube = test::box(64, 1.0);
  EXPECT_EQ(block_parts(cube, 1), (std::array<int, 3>{1, 1, 1}));
  EXPECT_EQ(block_parts(cube, 2), (std::array<int, 3>{2, 1, 1}));
  EXPECT_EQ(block_parts(cube, 3), (std::array<int, 3>{3, 1, 1}));
  EXPECT_EQ(block_parts(cube, 4), (std::array<int, 3>{2, 2, 1}));
  EXPECT_EQ(block_parts(cube, 8), (std::array<int, 3>{2, 2, 2}));
  EXPECT_EQ(block_parts(cube, 12), (std::array<int, 3>{3, 2, 2}));
  // Longest axis first: 40 x 10 x 10 cells take the first two factors along x (20 > 10 cells
  // per part after the first), the third along... x again (10 == 10: ties go to the lower axis).
  RegularGrid slab = test::box(11, 1.0);
  slab.dims = {41, 11, 11};
  EXPECT_EQ(block_parts(slab, 2), (std::array<int, 3>{2, 1, 1}));
  EXPECT_EQ(block_parts(slab, 4), (std::array<int, 3>{4, 1, 1}));
  EXPECT_EQ(block_parts(slab, 8), (std::array<int, 3>{8, 1, 1}));
  const BlockDecomposition d = split_into_blocks(Grid{slab}, std::array<int, 3>{3, 1, 1});
  ASSERT_EQ(d.blocks.size(), 3u);
  EXPECT_EQ(d.blocks[0].cell_lo[0], 0);
  EXPECT_EQ(d.blocks[0].cell_hi[0], 13);  // 40 / 3
  EXPECT_EQ(d.blocks[1].cell_hi[0], 26);  // 80 / 3
  EXPECT_EQ(d.blocks[2].cell_hi[0], 40);
  EXPECT_EQ(d.neighbour(0, 0, 1), 1);
  EXPECT_EQ(d.neighbour(0, 0, -1), -1);
  EXPECT_EQ(d.neighbour(1, 1, 1), -1);
}

TEST(SpatialBlocks, BadBlockCountsAndCellSubsetsAreInputErrors) {
  const Grid g = test::box(4, 1.0);  // 3 cells per axis
  EXPECT_THROW(split_into_blocks(g, 0), InputError);
  EXPECT_THROW(split_into_blocks(g, std::array<int, 3>{4, 1, 1}), InputError);
  EXPECT_THROW(split_into_blocks(g, std::array<int, 3>{1, 0, 1}), InputError);
  EXPECT_THROW(split_into_blocks(Grid{test::kuhn_box(2, 1.0)}, 7), InputError);  // 6 tets
  EXPECT_THROW(split_into_blocks(Grid{test::kuhn_box(2, 1.0)}, std::array<int, 3>{2, 1, 1}),
               InputError);
  const auto& c = test::block_cases().front();
  const GridTables& tables = test::block_tables(c.series.grid());
  for (const std::vector<std::int64_t>& bad :
       {std::vector<std::int64_t>{3, 2}, {1, 1}, {-1}, {cell_count(c.series.grid())}}) {
    ExtractOptions o = interval_options(c.alpha, c.beta);
    o.cells = bad;
    EXPECT_THROW(extract_interval_volume(c.series, tables.view(), o), InputError);
  }
}

TEST(SpatialBlocks, BlocksCoverEveryCellOnceAndShareOneLayerOfNodes) {
  for (const auto& c : test::block_cases()) {
    const Grid& grid = c.series.grid();
    for (const BlockDecomposition& d : splits(grid)) {
      const std::string what = c.name + " " + split_name(d);
      std::vector<int> owner(static_cast<std::size_t>(cell_count(grid)), -1);
      std::vector<std::set<int>> node_blocks(static_cast<std::size_t>(node_count(grid)));
      const int nv = cell_vertex_count(cell_kind(grid));
      for (const SpatialBlock& b : d.blocks) {
        EXPECT_FALSE(b.cells.empty()) << what;
        EXPECT_TRUE(std::is_sorted(b.cells.begin(), b.cells.end())) << what;
        std::array<std::int64_t, 8> nd{};
        for (std::int64_t cell : b.cells) {
          EXPECT_EQ(owner[static_cast<std::size_t>(cell)], -1) << what << ": cell in two blocks";
          owner[static_cast<std::size_t>(cell)] = b.index;
          cell_nodes(grid, cell, std::span<std::int64_t>(nd.data(), static_cast<std::size_t>(nv)));
          for (int v = 0; v < nv; ++v) node_blocks[static_cast<std::size_t>(nd[v])].insert(b.index);
        }
      }
      EXPECT_EQ(std::count(owner.begin(), owner.end(), -1), 0) << what;
      // Seam nodes: exactly the block's nodes that another block's cells use too.
      for (const SpatialBlock& b : d.blocks) {
        std::vector<std::int64_t> expected;
        for (std::size_t n = 0; n < node_blocks.size(); ++n)
          if (node_blocks[n].count(b.index) && node_blocks[n].size() > 1)
            expected.push_back(static_cast<std::int64_t>(n));
        EXPECT_EQ(b.seam_nodes, expected) << what << " block " << b.index;
      }
      if (cell_kind(grid) == CellKind::Hexahedron && d.blocks.size() > 1) {
        // One layer: a seam node of a two-block x split lies on the one plane between them.
        if (d.parts == std::array<int, 3>{2, 1, 1}) {
          const Index3 dims = grid_dims(grid);
          for (std::int64_t n : d.blocks[0].seam_nodes)
            EXPECT_EQ(n % dims[0], d.blocks[0].cell_hi[0]) << what;
        }
      }
    }
  }
}

TEST(SpatialBlocks, BlocksJoinToTheWholeVolumeBitForBit) {
  for (const auto& c : test::block_cases()) {
    const Grid& grid = c.series.grid();
    const GridTables& tables = test::block_tables(grid);
    const ExtractOptions eo = interval_options(c.alpha, c.beta);
    const SimplexMesh4 whole = extract_interval_volume(c.series, tables.view(), eo);
    ASSERT_GT(whole.simplices.size(), 1000u) << c.name;
    auto whole_keys = key_simplices(whole);
    std::sort(whole_keys.begin(), whole_keys.end());
    auto whole_volumes = simplex_volumes(whole);
    std::sort(whole_volumes.begin(), whole_volumes.end());
    const double whole_total = total_volume4(whole);
    double abs_sum = 0;
    for (double v : whole_volumes) abs_sum += std::abs(v);
    for (const BlockDecomposition& d : splits(grid)) {
      const std::string what = c.name + " " + split_name(d);
      std::vector<SimplexMesh4> blocks;
      std::vector<KeySimplex> union_keys;
      std::vector<double> union_volumes;
      double block_total_sum = 0;
      for (const SpatialBlock& b : d.blocks) {
        blocks.push_back(extract_block(c.series, tables, eo, b));
        EXPECT_EQ(blocks.back().origin, whole.origin) << what;
        const auto k = key_simplices(blocks.back());
        union_keys.insert(union_keys.end(), k.begin(), k.end());
        const auto v = simplex_volumes(blocks.back());
        union_volumes.insert(union_volumes.end(), v.begin(), v.end());
        block_total_sum += total_volume4(blocks.back());
      }
      // The same multiset of simplices by global keys, with the same orientation and cell.
      std::sort(union_keys.begin(), union_keys.end());
      EXPECT_TRUE(union_keys == whole_keys) << what;
      // The same multiset of per-simplex volumes, bit for bit (same points in the same vertex
      // order), so their exact sums are equal; the blocks' rounded totals, summed in another
      // order, differ from the whole's by at most the summation error of the two sums,
      // 2 (n - 1) u sum |v_i| (u = 2^-53: each partial sum rounds once).
      std::sort(union_volumes.begin(), union_volumes.end());
      EXPECT_TRUE(union_volumes == whole_volumes) << what;
      const double u = std::numeric_limits<double>::epsilon() / 2;
      EXPECT_LE(std::abs(block_total_sum - whole_total),
                2.0 * double(whole_volumes.size()) * u * abs_sum)
          << what;
      // Joined: the whole extraction's mesh itself (points numbered as it numbers them).
      const SimplexMesh4 joined = join_block_volumes(blocks, d.grid_nodes, d.grid_cells);
      EXPECT_TRUE(identical(joined, whole)) << what;
      EXPECT_EQ(total_volume4(joined), whole_total) << what;
    }
  }
}

TEST(SpatialBlocks, StreamedBlockPairsJoinToTheWholeStreamPieceByPiece) {
  for (const auto& c : test::block_cases()) {
    const Grid& grid = c.series.grid();
    const GridTables& tables = test::block_tables(grid);
    const ExtractOptions eo = interval_options(c.alpha, c.beta);
    std::vector<ExtractedPiece> pieces;
    extract_interval_volume_streaming(c.series, tables.view(), eo,
                                      [&](const ExtractedPiece& p) { pieces.push_back(p); });
    const BlockDecomposition d = split_into_blocks(grid, 3);
    // block_pairs[b][k]: block b's pair k (its own local mesh, with keys).
    std::vector<std::vector<SimplexMesh4>> block_pairs(d.blocks.size());
    for (const SpatialBlock& b : d.blocks)
      stream_block_pair_volumes(c.series, tables, eo, b, [&](const PairVolume& p) {
        EXPECT_EQ(p.pair_count, pieces.size());
        block_pairs[static_cast<std::size_t>(b.index)].push_back(p.mesh);
      });
    BlockJoiner joiner(d.grid_nodes);
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      // Blocks in reverse order: the join does not depend on the order they arrive in.
      std::vector<const SimplexMesh4*> arrived;
      for (std::size_t b = d.blocks.size(); b-- > 0;) {
        ASSERT_EQ(block_pairs[b].size(), pieces.size()) << c.name;
        arrived.push_back(&block_pairs[b][k]);
      }
      const ExtractedPiece& joined = joiner.add(pieces[k].step, arrived);
      EXPECT_EQ(joined.step, pieces[k].step) << c.name;
      EXPECT_EQ(joined.first_point, pieces[k].first_point) << c.name << " pair " << k;
      EXPECT_TRUE(identical(joined.mesh, pieces[k].mesh)) << c.name << " pair " << k;
    }
  }
}

TEST(SpatialBlocks, TheJoinRefusesACellFromTwoBlocks) {
  const auto& c = test::block_cases().front();
  const GridTables& tables = test::block_tables(c.series.grid());
  const BlockDecomposition d = split_into_blocks(c.series.grid(), 2);
  const SimplexMesh4 b0 = extract_block(c.series, tables, interval_options(c.alpha, c.beta),
                                        d.blocks[0]);
  const std::vector<SimplexMesh4> twice{b0, b0};
  EXPECT_THROW(join_block_volumes(twice, d.grid_nodes, d.grid_cells), std::logic_error);
}

}  // namespace
}  // namespace tviv
