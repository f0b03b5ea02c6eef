// validate_interval_volume on a volume held in memory (what `tviv extract --boundaries` and
// `--slice` check): the facet certificate (check_facets_certified, the default where the table
// is given) against the exhaustive per-facet form. The same report on correct volumes (regular,
// curvilinear, tetrahedral and plateau grids); both fail on each broken one, the certificate
// naming the cell; a point duplicated across the step two pairs share is caught; a volume not
// listed pair by pair falls back to the per-facet form and says so.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/validate/consistency.hpp"
#include "tviv/validate/consistency_stream.hpp"
#include "volume_fixtures.hpp"

namespace tviv {
namespace {

constexpr double kAlpha = -0.3, kBeta = 0.4;

double wavy(const Vec3& p, double t) {
  return std::sin(7 * p[0] + 4 * t) + std::cos(5 * p[1] - t) * p[2];
}

// Every node below alpha sits exactly at alpha (a plateau, as integer data has).
double plateau(const Vec3& p, double t) { return std::max(kAlpha, wavy(p, t)); }

const std::vector<double> kTimes{0.0, 0.3, 0.6};

TimeSeries regular_series() { return test::series_of(test::box(8, 0.9), kTimes, wavy); }
TimeSeries curvilinear_series() { return test::series_of(test::warped_box(7, 0.9), kTimes, wavy); }
TimeSeries mirrored_series() { return test::series_of(test::warped_box(7, 0.9, -1.0), kTimes, wavy); }
TimeSeries tetrahedral_series() { return test::series_of(test::kuhn_box(5, 0.9), kTimes, wavy); }
TimeSeries plateau_series() { return test::series_of(test::box(8, 0.9), kTimes, plateau); }

const IntervalTable& table_for(const TimeSeries& s) {
  return cell_kind(s.grid()) == CellKind::Hexahedron ? test::cube4_table() : test::prism_table();
}

SimplexMesh4 extract(const TimeSeries& s) {
  ExtractTables tables;
  (cell_kind(s.grid()) == CellKind::Hexahedron ? tables.cube4 : tables.prism) = &table_for(s);
  ExtractOptions o;
  o.alpha = kAlpha;
  o.beta = kBeta;
  return extract_interval_volume(s, tables, o);
}

// The in-memory checks (no TetGen: its child processes are slow) in one form.
ConsistencyReport check(const TimeSeries& s, const SimplexMesh4& mesh, bool exhaustive) {
  ValidateOptions vo;
  vo.tetgen = false;
  return validate_interval_volume(mesh, volume_context(s, 0, s.step_count() - 1, kAlpha, kBeta), vo,
                                  FacetCheckForm{&table_for(s), exhaustive, &s});
}

void expect_same_report_on_correct(const TimeSeries& s) {
  const SimplexMesh4 mesh = extract(s);
  ASSERT_GT(mesh.simplices.size(), 500u);
  const ConsistencyReport fast = check(s, mesh, false), full = check(s, mesh, true);
  EXPECT_TRUE(full.passed()) << full.summary();
  EXPECT_TRUE(fast.passed()) << fast.summary();
  EXPECT_EQ(fast.summary(), full.summary());  // every check, the facets' detail included
  EXPECT_EQ(fast.find("facets")->detail.find("per-facet form"), std::string::npos);
  EXPECT_EQ(fast.facets.facets, full.facets.facets);
  EXPECT_EQ(fast.facets.interior, full.facets.interior);
  EXPECT_EQ(fast.facets.on_alpha, full.facets.on_alpha);
  EXPECT_EQ(fast.facets.on_beta, full.facets.on_beta);
  EXPECT_EQ(fast.facets.on_grid, full.facets.on_grid);
  EXPECT_EQ(fast.facets.on_time_start, full.facets.on_time_start);
  EXPECT_EQ(fast.facets.on_time_end, full.facets.on_time_end);
  EXPECT_GT(fast.facets.interior, 0u);
  EXPECT_GT(fast.facets.on_alpha + fast.facets.on_beta, 0u);
  // And the streamed check (the certificate pair by pair) gives that report too.
  ValidateOptions vo;
  vo.tetgen = false;
  StreamingConsistency streamed(volume_context(s, 0, s.step_count() - 1, kAlpha, kBeta), vo,
                                FacetCheckForm{&table_for(s), false, &s});
  ExtractTables tables;
  (cell_kind(s.grid()) == CellKind::Hexahedron ? tables.cube4 : tables.prism) = &table_for(s);
  ExtractOptions o;
  o.alpha = kAlpha;
  o.beta = kBeta;
  extract_interval_volume_streaming(s, tables, o, [&](const ExtractedPiece& p) { streamed.add(p); });
  EXPECT_EQ(streamed.finish().summary(), fast.summary());
}

TEST(ConsistencyInMemory, CertificateGivesTheExhaustiveReportOnARegularGrid) {
  expect_same_report_on_correct(regular_series());
}
TEST(ConsistencyInMemory, CertificateGivesTheExhaustiveReportOnCurvilinearGrids) {
  expect_same_report_on_correct(curvilinear_series());
  expect_same_report_on_correct(mirrored_series());
}
TEST(ConsistencyInMemory, CertificateGivesTheExhaustiveReportOnATetrahedralGrid) {
  expect_same_report_on_correct(tetrahedral_series());
}
TEST(ConsistencyInMemory, CertificateGivesTheExhaustiveReportOnAPlateau) {
  const TimeSeries s = plateau_series();
  ASSERT_GE(test::simplex_inside_plateau(extract(s), kAlpha), 0) << "the fixture has no plateau";
  expect_same_report_on_correct(s);
}

// A simplex of the second pair all of whose facets are shared.
std::size_t interior_simplex_of_second_pair(const TimeSeries& s, const SimplexMesh4& m) {
  const std::vector<int> shared = test::shared_facet_counts(m);
  const std::uint64_t cells = static_cast<std::uint64_t>(cell_count(s.grid()));
  for (std::size_t i = 0; i < m.simplices.size(); ++i)
    if (shared[i] == 5 && m.simplex_cell[i] / cells == 1) return i;
  ADD_FAILURE() << "no interior simplex in the second pair";
  return 0;
}

using Edit = std::function<void(const TimeSeries&, SimplexMesh4&)>;

// Both forms fail the facet check on the edited volume; the certificate names a cell.
void expect_both_fail(const TimeSeries& s, const Edit& edit, const std::string& certificate_says) {
  SimplexMesh4 mesh = extract(s);
  edit(s, mesh);
  const ConsistencyReport fast = check(s, mesh, false), full = check(s, mesh, true);
  EXPECT_FALSE(full.find("facets")->passed) << full.summary();
  EXPECT_FALSE(fast.find("facets")->passed) << fast.summary();
  EXPECT_NE(fast.find("facets")->worst.find(certificate_says), std::string::npos) << fast.summary();
  EXPECT_GE(fast.find("facets")->worst_cell, 0) << fast.summary();
}

TEST(ConsistencyInMemory, BothFormsFailADroppedSimplex) {
  for (const TimeSeries& s : {regular_series(), curvilinear_series()})
    expect_both_fail(s, [](const TimeSeries& s, SimplexMesh4& m) {
      const std::size_t i = interior_simplex_of_second_pair(s, m);
      m.simplices.erase(m.simplices.begin() + static_cast<std::ptrdiff_t>(i));
      m.simplex_cell.erase(m.simplex_cell.begin() + static_cast<std::ptrdiff_t>(i));
    }, "simplices, its table entry");
}

TEST(ConsistencyInMemory, BothFormsFailAFlippedSimplex) {
  expect_both_fail(curvilinear_series(), [](const TimeSeries& s, SimplexMesh4& m) {
    std::swap(m.simplices[interior_simplex_of_second_pair(s, m)][0],
              m.simplices[interior_simplex_of_second_pair(s, m)][1]);
  }, "other orientation");
}

TEST(ConsistencyInMemory, BothFormsFailADuplicatedSimplex) {
  expect_both_fail(plateau_series(), [](const TimeSeries& s, SimplexMesh4& m) {
    const std::size_t i = interior_simplex_of_second_pair(s, m);
    m.simplices.insert(m.simplices.begin() + static_cast<std::ptrdiff_t>(i), m.simplices[i]);
    m.simplex_cell.insert(m.simplex_cell.begin() + static_cast<std::ptrdiff_t>(i), m.simplex_cell[i]);
  }, "simplices, its table entry");
}

// The second pair's simplices use a copy of every point they share with the first pair on
// step 1 (same key, same position, appended): a crack along the whole shared step, which no
// cell of either pair shows on its own (each is its table entry on its keys). Caught because a
// pair also holds the previous pair's points on its first step: two points with one key.
TEST(ConsistencyInMemory, BothFormsFailAPointDuplicatedAcrossTheSharedStep) {
  expect_both_fail(regular_series(), [](const TimeSeries& s, SimplexMesh4& m) {
    const std::uint64_t cells = static_cast<std::uint64_t>(cell_count(s.grid()));
    const std::uint64_t nodes = static_cast<std::uint64_t>(node_count(s.grid()));
    std::vector<std::uint8_t> first_pair_uses(m.points.size(), 0);
    for (std::size_t i = 0; i < m.simplices.size(); ++i)
      if (m.simplex_cell[i] / cells == 0)
        for (const auto v : m.simplices[i]) first_pair_uses[v] = 1;
    std::vector<std::uint32_t> copy(m.points.size(), ~std::uint32_t{0});
    std::uint64_t copied = 0;
    const std::size_t original_points = m.points.size();
    for (std::size_t i = 0; i < m.simplices.size(); ++i) {
      if (m.simplex_cell[i] / cells != 1) continue;
      for (auto& v : m.simplices[i]) {
        if (v >= original_points || !first_pair_uses[v]) continue;
        const VertexKey& k = m.keys[v];
        if (k.a / nodes != 1 || k.b / nodes != 1) continue;
        if (copy[v] == ~std::uint32_t{0}) {
          copy[v] = static_cast<std::uint32_t>(m.points.size());
          m.points.push_back(m.points[v]);
          m.keys.push_back(m.keys[v]);
          m.values.push_back(m.values[v]);
          ++copied;
        }
        v = copy[v];
      }
    }
    ASSERT_GT(copied, 0u);
  }, "two points share the vertex key");
}

// A volume whose pairs are interleaved cannot be read run by run: the per-facet form, said so.
TEST(ConsistencyInMemory, AVolumeNotListedPairByPairIsCheckedPerFacet) {
  const TimeSeries s = regular_series();
  SimplexMesh4 mesh = extract(s);
  std::rotate(mesh.simplices.begin(), mesh.simplices.begin() + 1, mesh.simplices.end());
  std::rotate(mesh.simplex_cell.begin(), mesh.simplex_cell.begin() + 1, mesh.simplex_cell.end());
  const ConsistencyReport fast = check(s, mesh, false), full = check(s, mesh, true);
  EXPECT_TRUE(fast.find("facets")->passed) << fast.summary();
  EXPECT_NE(fast.find("facets")->detail.find("per-facet form: its simplices are not listed pair by pair"),
            std::string::npos) << fast.summary();
  EXPECT_EQ(fast.facets.facets, full.facets.facets);
}

}  // namespace
}  // namespace tviv
