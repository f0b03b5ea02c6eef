// The facet check over spatial blocks (validate/block_seams.hpp): per-block checks plus the seam
// check give check_facets' counts on the whole volume exactly, on every grid kind and split; a
// crack or a flipped simplex at a seam is reported there (negative controls); the wire form of
// the seam facets round-trips.
#include <gtest/gtest.h>

#include <algorithm>

#include "block_fixtures.hpp"
#include "tviv/core/error.hpp"
#include "tviv/geometry/spatial_blocks.hpp"
#include "tviv/validate/block_seams.hpp"
#include "tviv/validate/mutations.hpp"

namespace tviv {
namespace {

bool same_counts(const FacetCounts& a, const FacetCounts& b) {
  return a.facets == b.facets && a.interior == b.interior && a.on_alpha == b.on_alpha &&
         a.on_beta == b.on_beta && a.on_grid == b.on_grid && a.on_time_start == b.on_time_start &&
         a.on_time_end == b.on_time_end && a.unmatched == b.unmatched &&
         a.overshared == b.overshared && a.same_orientation == b.same_orientation;
}

struct BlockRun {
  BlockDecomposition blocks;
  std::vector<SimplexMesh4> meshes;
};

BlockRun extract_blocks(const test::BlockCase& c, const BlockDecomposition& d) {
  BlockRun r{d, {}};
  for (const SpatialBlock& b : d.blocks)
    r.meshes.push_back(extract_block(c.series, test::block_tables(c.series.grid()),
                                     interval_options(c.alpha, c.beta), b));
  return r;
}

BoundaryClassifier classifier_of(const test::BlockCase& c) {
  return BoundaryClassifier(c.series.grid_ptr(), 0, c.series.step_count() - 1, c.alpha, c.beta);
}

std::vector<BlockDecomposition> splits(const Grid& grid) {
  std::vector<BlockDecomposition> out;
  for (int b = 1; b <= 4; ++b) out.push_back(split_into_blocks(grid, b));
  if (cell_kind(grid) == CellKind::Hexahedron)
    for (const std::array<int, 3> parts : {std::array<int, 3>{1, 2, 1}, {2, 2, 2}})
      out.push_back(split_into_blocks(grid, parts));
  return out;
}

TEST(BlockSeams, BlocksAndSeamsCountTheWholeVolumesFacets) {
  for (const auto& c : test::block_cases()) {
    const BoundaryClassifier classifier = classifier_of(c);
    const SimplexMesh4 whole =
        extract_interval_volume(c.series, test::block_tables(c.series.grid()).view(),
                                interval_options(c.alpha, c.beta));
    FacetCounts whole_counts;
    const ConsistencyCheck w = check_facets(whole, classifier, &whole_counts);
    ASSERT_TRUE(w.passed) << c.name << ": " << w.summary();
    for (const BlockDecomposition& d : splits(c.series.grid())) {
      const std::string what = c.name + " " + std::to_string(d.blocks.size()) + " blocks (" +
                               std::to_string(d.parts[0]) + "x" + std::to_string(d.parts[1]) +
                               "x" + std::to_string(d.parts[2]) + ")";
      const BlockRun r = extract_blocks(c, d);
      FacetCounts counts;
      const ConsistencyCheck check = check_facets_in_blocks(r.meshes, d, classifier, &counts);
      EXPECT_TRUE(check.passed) << what << ": " << check.summary();
      EXPECT_TRUE(same_counts(counts, whole_counts)) << what << ": " << check.detail << " vs "
                                                     << w.detail;
      EXPECT_EQ(check.detail, w.detail) << what;
      // Seam facets exist exactly when there is a seam; with one block none are deferred.
      std::uint64_t seam = 0;
      for (std::size_t b = 0; b < d.blocks.size(); ++b) {
        const BlockFacetCheck part =
            check_block_facets(r.meshes[b], d, static_cast<int>(b), classifier);
        seam += part.seam.size();
        if (d.grid_kind != GridKind::Tetrahedral)
          for (const SeamFacet& f : part.seam) {
            ASSERT_GE(f.plane, 0) << what;
            EXPECT_GE(d.neighbour(static_cast<int>(b), f.plane / 2, f.plane % 2 ? 1 : -1), 0);
          }
      }
      if (d.blocks.size() == 1) EXPECT_EQ(seam, 0u) << what;
      else EXPECT_GT(seam, 0u) << what;
    }
  }
}

TEST(BlockSeams, PairwiseExchangeAcrossEachPlaneIsEnoughOnStructuredSplits) {
  // What a rank does: pool its own seam facets on a plane with its neighbour's on that plane.
  // Summed over the planes (each counted once, by its lower block), the seam counts are the
  // pooled ones.
  for (const auto& c : test::block_cases()) {
    if (cell_kind(c.series.grid()) != CellKind::Hexahedron) continue;
    const BoundaryClassifier classifier = classifier_of(c);
    const BlockRun r = extract_blocks(c, split_into_blocks(c.series.grid(), std::array<int, 3>{2, 2, 1}));
    std::vector<BlockFacetCheck> parts;
    for (std::size_t b = 0; b < r.meshes.size(); ++b)
      parts.push_back(check_block_facets(r.meshes[b], r.blocks, static_cast<int>(b), classifier));
    std::vector<std::vector<SeamFacet>> all;
    for (const auto& p : parts) all.push_back(p.seam);
    FacetCounts pooled;
    ASSERT_TRUE(check_seam_facets(all, classifier, &pooled).passed) << c.name;
    FacetCounts pairwise;
    for (std::size_t b = 0; b < parts.size(); ++b)
      for (int axis = 0; axis < 3; ++axis) {
        const int n = r.blocks.neighbour(static_cast<int>(b), axis, 1);
        if (n < 0) continue;
        std::vector<std::vector<SeamFacet>> two(2);
        for (const SeamFacet& f : parts[b].seam)
          if (f.plane == 2 * axis + 1) two[0].push_back(f);
        // The neighbour's list arrives on the wire.
        std::vector<SeamFacet> theirs;
        for (const SeamFacet& f : parts[static_cast<std::size_t>(n)].seam)
          if (f.plane == 2 * axis) theirs.push_back(f);
        two[1] = decode_seam_facets(encode_seam_facets(theirs));
        FacetCounts k;
        EXPECT_TRUE(check_seam_facets(two, classifier, &k).passed) << c.name;
        pairwise.facets += k.facets;
        pairwise.interior += k.interior;
        pairwise.unmatched += k.unmatched;
        pairwise.on_alpha += k.on_alpha;
        pairwise.on_beta += k.on_beta;
        pairwise.on_grid += k.on_grid;
        pairwise.on_time_start += k.on_time_start;
        pairwise.on_time_end += k.on_time_end;
      }
    EXPECT_TRUE(same_counts(pairwise, pooled)) << c.name;
  }
}

// The first simplex of block 0 that has a face on a seam, or -1.
std::int64_t seam_simplex(const BlockRun& r, const BoundaryClassifier& classifier) {
  const BlockFacetCheck part = check_block_facets(r.meshes[0], r.blocks, 0, classifier);
  if (part.seam.empty()) return -1;
  const std::uint64_t cell = part.seam.front().cell;
  for (std::size_t s = 0; s < r.meshes[0].simplex_cell.size(); ++s)
    if (r.meshes[0].simplex_cell[s] == cell) {
      // A simplex of that cell that has this face: all four keys among its five.
      const auto& keys = part.seam.front().keys;
      int found = 0;
      for (auto v : r.meshes[0].simplices[s])
        found += std::count(keys.begin(), keys.end(), r.meshes[0].keys[v]) > 0;
      if (found == 4) return static_cast<std::int64_t>(s);
    }
  return -1;
}

TEST(BlockSeams, ACrackAtASeamIsReported) {
  for (const auto& c : test::block_cases()) {
    const BoundaryClassifier classifier = classifier_of(c);
    BlockRun r = extract_blocks(c, split_into_blocks(c.series.grid(), 2));
    const std::int64_t s = seam_simplex(r, classifier);
    ASSERT_GE(s, 0) << c.name;
    ASSERT_TRUE(check_facets_in_blocks(r.meshes, r.blocks, classifier).passed) << c.name;
    // Dropped on one side of the seam: its seam face is used once, on no boundary.
    SimplexMesh4& m = r.meshes[0];
    m.simplices.erase(m.simplices.begin() + s);
    m.simplex_cell.erase(m.simplex_cell.begin() + s);
    FacetCounts counts;
    const ConsistencyCheck check = check_facets_in_blocks(r.meshes, r.blocks, classifier, &counts);
    EXPECT_FALSE(check.passed) << c.name;
    EXPECT_GT(counts.unmatched, 0u) << c.name;
    // The seam check alone sees it: block 1's use of the face has no partner.
    std::vector<std::vector<SeamFacet>> seams;
    for (std::size_t b = 0; b < r.meshes.size(); ++b)
      seams.push_back(check_block_facets(r.meshes[b], r.blocks, static_cast<int>(b), classifier).seam);
    FacetCounts seam_counts;
    const ConsistencyCheck seam = check_seam_facets(seams, classifier, &seam_counts);
    EXPECT_FALSE(seam.passed) << c.name;
    EXPECT_GE(seam_counts.unmatched, 1u) << c.name;
    EXPECT_NE(seam.worst.find("a crack"), std::string::npos) << seam.worst;
  }
}

TEST(BlockSeams, AFlippedSimplexAtASeamIsReported) {
  for (const auto& c : test::block_cases()) {
    const BoundaryClassifier classifier = classifier_of(c);
    BlockRun r = extract_blocks(c, split_into_blocks(c.series.grid(), 2));
    const std::int64_t s = seam_simplex(r, classifier);
    ASSERT_GE(s, 0) << c.name;
    auto& simplex = r.meshes[0].simplices[static_cast<std::size_t>(s)];
    std::swap(simplex[0], simplex[1]);  // the other orientation (a wrong table entry's sign)
    std::vector<std::vector<SeamFacet>> seams;
    for (std::size_t b = 0; b < r.meshes.size(); ++b)
      seams.push_back(check_block_facets(r.meshes[b], r.blocks, static_cast<int>(b), classifier).seam);
    FacetCounts seam_counts;
    EXPECT_FALSE(check_seam_facets(seams, classifier, &seam_counts).passed) << c.name;
    EXPECT_GE(seam_counts.same_orientation, 1u) << c.name;
    EXPECT_FALSE(check_facets_in_blocks(r.meshes, r.blocks, classifier).passed) << c.name;
  }
}

TEST(BlockSeams, TheSeamCheckIgnoresTheOrderOfTheLists) {
  const auto& c = test::block_cases().front();
  const BoundaryClassifier classifier = classifier_of(c);
  const BlockRun r = extract_blocks(c, split_into_blocks(c.series.grid(), 4));
  std::vector<std::vector<SeamFacet>> seams;
  for (std::size_t b = 0; b < r.meshes.size(); ++b)
    seams.push_back(check_block_facets(r.meshes[b], r.blocks, static_cast<int>(b), classifier).seam);
  FacetCounts forward, backward;
  const ConsistencyCheck a = check_seam_facets(seams, classifier, &forward);
  std::reverse(seams.begin(), seams.end());
  const ConsistencyCheck b = check_seam_facets(seams, classifier, &backward);
  EXPECT_EQ(a.summary(), b.summary());
  EXPECT_TRUE(same_counts(forward, backward));
}

TEST(BlockSeams, WireFormRoundTripsAndRefusesATruncatedBuffer) {
  SeamFacet f;
  f.keys = {VertexKey{1, 1, 0}, VertexKey{2, 900000000000ull, 1}, VertexKey{7, 9, 0},
            VertexKey{~0ull, ~0ull, 1}};
  f.sign = -1;
  f.plane = 5;
  f.block = 1234567;
  f.cell = 0x0123456789abcdefull;
  SeamFacet g = f;
  g.sign = 1;
  g.plane = -1;
  g.block = 0;
  const std::vector<SeamFacet> in{f, g};
  const auto bytes = encode_seam_facets(in);
  EXPECT_EQ(bytes.size(), 2 * kSeamFacetWireBytes);
  EXPECT_EQ(decode_seam_facets(bytes), in);
  EXPECT_THROW(decode_seam_facets(std::span<const std::uint8_t>(bytes.data(), bytes.size() - 1)),
               InputError);
}

}  // namespace
}  // namespace tviv

namespace tviv {
namespace {

TEST(BlockSeams, StreamedBlockPairsPoolToTheWholeVolumesFacets) {
  // A rank streaming its block pair by pair: each pair's check defers its seam faces and the
  // faces on the steps it shares with the pairs next to it; pooling every list gives the whole
  // volume's counts.
  for (const auto& c : test::block_cases()) {
    const BoundaryClassifier classifier = classifier_of(c);
    const GridTables& tables = test::block_tables(c.series.grid());
    const ExtractOptions eo = interval_options(c.alpha, c.beta);
    FacetCounts whole_counts;
    check_facets(extract_interval_volume(c.series, tables.view(), eo), classifier, &whole_counts);
    const BlockDecomposition d = split_into_blocks(c.series.grid(), 2);
    std::vector<BlockFacetCheck> parts;
    std::vector<std::vector<SeamFacet>> seams;
    std::uint64_t step_faces = 0;
    SimplexMesh4 first_pair;
    for (const SpatialBlock& b : d.blocks)
      stream_block_pair_volumes(c.series, tables, eo, b, [&](const PairVolume& p) {
        if (b.index == 0 && p.pair_index == 0) first_pair = p.mesh;
        parts.push_back(check_block_facets(p.mesh, d, b.index, classifier, true));
        for (const SeamFacet& f : parts.back().seam) step_faces += f.plane >= 6;
        seams.push_back(parts.back().seam);
      });
    EXPECT_GT(step_faces, 0u) << c.name;
    FacetCounts seam_counts, total;
    const ConsistencyCheck seam = check_seam_facets(seams, classifier, &seam_counts);
    const ConsistencyCheck merged = merge_block_facet_checks(parts, seam, seam_counts, &total);
    EXPECT_TRUE(merged.passed) << c.name << ": " << merged.summary();
    EXPECT_TRUE(same_counts(total, whole_counts)) << c.name << ": " << merged.detail;
    // Without deferring the step faces, a pair's faces on an inner step are cracks.
    EXPECT_FALSE(check_block_facets(first_pair, d, 0, classifier).check.passed) << c.name;
    const BlockFacetCheck deferred = check_block_facets(first_pair, d, 0, classifier, true);
    EXPECT_TRUE(deferred.check.passed) << c.name << ": " << deferred.check.summary();
  }
}

}  // namespace
}  // namespace tviv

namespace tviv {
namespace {

TEST(BlockSeams, ACellRetriangulatedByAnotherTableEntryAtASeamIsReported) {
  // One block lists a cell by another entry (its x-mirrored case's, mapped back: the same region,
  // its y and z faces triangulated differently), as a rank with a different table would. With
  // one block per y layer every cell touches a y seam, so the changed faces meet the neighbour's
  // unchanged ones there.
  const std::vector<double> times{0.0, 0.3};
  const TimeSeries series = test::series_of(test::box(7, 1.0), times, test::block_field);
  const double alpha = -0.2, beta = 0.5;
  const SimplexMesh4 whole =
      extract_interval_volume(series, test::block_tables(series.grid()).view(),
                              interval_options(alpha, beta));
  const auto mutated =
      retriangulate_cell_mirrored(whole, series, alpha, beta, *test::block_tables(series.grid()).interval);
  ASSERT_TRUE(mutated.has_value());
  const BlockDecomposition d = split_into_blocks(series.grid(), std::array<int, 3>{1, 6, 1});
  // Block meshes cut out of a whole mesh by cell (sharing its points).
  auto cut = [&](const SimplexMesh4& m) {
    std::vector<int> block_of(static_cast<std::size_t>(d.grid_cells));
    for (const SpatialBlock& b : d.blocks)
      for (std::int64_t c : b.cells) block_of[static_cast<std::size_t>(c)] = b.index;
    std::vector<SimplexMesh4> out(d.blocks.size(), m);
    for (auto& o : out) {
      o.simplices.clear();
      o.simplex_cell.clear();
    }
    for (std::size_t s = 0; s < m.simplices.size(); ++s) {
      const auto cell = m.simplex_cell[s] % static_cast<std::uint64_t>(d.grid_cells);
      SimplexMesh4& o = out[static_cast<std::size_t>(block_of[cell])];
      o.simplices.push_back(m.simplices[s]);
      o.simplex_cell.push_back(m.simplex_cell[s]);
    }
    return out;
  };
  const BoundaryClassifier classifier(series.grid_ptr(), 0, 1, alpha, beta);
  ASSERT_TRUE(check_facets_in_blocks(cut(whole), d, classifier).passed);
  const std::vector<SimplexMesh4> blocks = cut(mutated->mesh);
  std::vector<std::vector<SeamFacet>> seams;
  for (std::size_t b = 0; b < blocks.size(); ++b)
    seams.push_back(check_block_facets(blocks[b], d, static_cast<int>(b), classifier).seam);
  FacetCounts seam_counts;
  const ConsistencyCheck seam = check_seam_facets(seams, classifier, &seam_counts);
  EXPECT_FALSE(seam.passed) << seam.summary();
  EXPECT_GT(seam_counts.unmatched, 0u);
  FacetCounts whole_counts, block_counts;
  const ConsistencyCheck w = check_facets(mutated->mesh, classifier, &whole_counts);
  const ConsistencyCheck b = check_facets_in_blocks(blocks, d, classifier, &block_counts);
  EXPECT_FALSE(b.passed);
  // The same faults as the whole volume's check finds.
  EXPECT_EQ(b.detail, w.detail);
}

}  // namespace
}  // namespace tviv
