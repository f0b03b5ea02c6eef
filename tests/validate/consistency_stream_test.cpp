// StreamingConsistency: the checks run pair by pair give the report validate_interval_volume
// gives on the whole volume, and a defect across two pairs (a crack in their common time step)
// is found, not hidden by the cut between the pairs.
#include <gtest/gtest.h>

#include <cmath>
#include <span>
#include <vector>

#include "tviv/geometry/extract.hpp"
#include "tviv/validate/consistency.hpp"
#include "tviv/validate/consistency_stream.hpp"
#include "volume_fixtures.hpp"

namespace tviv {
namespace {

// Six steps of a wavy field on 10^3 nodes: every pair has crossings, inverted simplices are
// possible, and the shared time steps carry thousands of facets.
TimeSeries wavy_series() {
  return test::series_of(test::box(10, 0.9), {0.0, 0.2, 0.4, 0.6, 0.8, 1.0},
                         [](const Vec3& p, double t) {
                           return std::sin(7 * p[0] + 4 * t) + std::cos(5 * p[1] - t) * p[2];
                         });
}

ExtractOptions options() {
  ExtractOptions o;
  o.alpha = -0.3;
  o.beta = 0.4;
  return o;
}

ValidateOptions checks() {
  ValidateOptions vo;
  vo.tetgen = false;
  vo.expected_volume = 1.0;  // wrong on purpose: the volume check's verdict and detail compared
  vo.expected_volume_what = "a made-up figure";
  return vo;
}

void expect_same(const ConsistencyReport& a, const ConsistencyReport& b) {
  ASSERT_EQ(a.checks.size(), b.checks.size());
  for (std::size_t i = 0; i < a.checks.size(); ++i) {
    SCOPED_TRACE(a.checks[i].name);
    EXPECT_EQ(a.checks[i].name, b.checks[i].name);
    EXPECT_EQ(a.checks[i].passed, b.checks[i].passed);
    EXPECT_EQ(a.checks[i].checked, b.checks[i].checked);
    EXPECT_EQ(a.checks[i].failures, b.checks[i].failures);
    EXPECT_EQ(a.checks[i].detail, b.checks[i].detail);
    EXPECT_EQ(a.checks[i].worst, b.checks[i].worst);
    EXPECT_EQ(a.checks[i].worst_index, b.checks[i].worst_index);
    EXPECT_EQ(a.checks[i].worst_cell, b.checks[i].worst_cell);
  }
  EXPECT_EQ(a.facets.facets, b.facets.facets);
  EXPECT_EQ(a.facets.interior, b.facets.interior);
  EXPECT_EQ(a.facets.on_time_start, b.facets.on_time_start);
  EXPECT_EQ(a.facets.on_time_end, b.facets.on_time_end);
  EXPECT_EQ(a.facets.unmatched, b.facets.unmatched);
  EXPECT_EQ(a.volumes.positive, b.volumes.positive);
  EXPECT_EQ(a.volumes.inverted, b.volumes.inverted);
  EXPECT_EQ(a.volumes.total, b.volumes.total);  // same summation order: same bits
  EXPECT_EQ(a.simplices, b.simplices);
  EXPECT_EQ(a.vertices, b.vertices);
}

// Runs the streamed checks, letting `edit` change each piece first (and the whole mesh the same
// way), and compares with the whole-volume checks.
template <class Edit>
void compare(Edit edit, ConsistencyReport* streamed_out = nullptr, bool all_checks = false) {
  const TimeSeries s = wavy_series();
  const VolumeContext ctx = volume_context(s, 0, s.step_count() - 1, options().alpha, options().beta);
  static const auto cube3 = make_interval_table(make_cube(3));
  ValidateOptions vo = checks();
  if (all_checks) {  // what `tviv validate` runs: slices at both ends and TetGen
    vo.tetgen = true;
    vo.table3 = cube3.get();
    vo.series = &s;
  }
  StreamingConsistency streamed(ctx, vo);
  SimplexMesh4 whole;
  extract_interval_volume_streaming(s, ExtractTables{&test::cube4_table(), nullptr}, options(),
                                    [&](const ExtractedPiece& p) {
                                      ExtractedPiece q = p;
                                      edit(q);
                                      streamed.add(q);
                                      append_piece(whole, q);
                                    });
  const ConsistencyReport a = validate_interval_volume(whole, ctx, vo);
  const ConsistencyReport b = streamed.finish();
  ASSERT_GT(whole.simplices.size(), 1000u);
  expect_same(a, b);
  if (streamed_out) *streamed_out = b;
}

TEST(ConsistencyStream, SameReportAsTheWholeVolume) {
  ConsistencyReport r;
  compare([](ExtractedPiece&) {}, &r);
  EXPECT_TRUE(r.find("facets")->passed) << r.summary();
  EXPECT_FALSE(r.find("volume")->passed);  // the made-up expected volume
  EXPECT_GT(r.facets.interior, 0u);
}

TEST(ConsistencyStream, SlicesAndTetgenAtTheEndsGiveTheSameReport) {
  ConsistencyReport r;
  compare([](ExtractedPiece&) {}, &r, true);
  ASSERT_NE(r.find("slice@step1"), nullptr) << r.summary();
  ASSERT_NE(r.find("slice@step6"), nullptr) << r.summary();
  EXPECT_TRUE(r.find("slice@step1")->passed) << r.summary();
  EXPECT_TRUE(r.find("slice@step6")->passed) << r.summary();
  ASSERT_NE(r.find("tetgen:alpha@t2"), nullptr) << r.summary();
}

TEST(ConsistencyStream, FindsACrackInTheTimeStepTwoPairsShare) {
  // Drop the first simplex of pair 2 that has a facet in t_2 (the step it shares with pair 1):
  // its facet there (and its other facets) are left unmatched, and pair 1's facet in t_2 is
  // matched by nothing: the streamed counts must equal the whole-volume ones.
  ConsistencyReport r;
  compare(
      [](ExtractedPiece& p) {
        if (p.step != 2) return;
        auto& m = p.mesh;
        for (std::size_t s = 0; s < m.simplices.size(); ++s) {
          int on_t2 = 0;
          for (std::uint32_t v : m.simplices[s])
            on_t2 += v >= p.first_point ? m.points[v - p.first_point][3] == 0.4 : 1;
          if (on_t2 >= 4) {
            m.simplices.erase(m.simplices.begin() + static_cast<std::ptrdiff_t>(s));
            m.simplex_cell.erase(m.simplex_cell.begin() + static_cast<std::ptrdiff_t>(s));
            return;
          }
        }
        ADD_FAILURE() << "no simplex of pair 2 touches t_2 with a facet";
      },
      &r);
  EXPECT_FALSE(r.find("facets")->passed) << r.summary();
  EXPECT_GT(r.facets.unmatched, 0u);
}

TEST(ConsistencyStream, FindsASameOrientationPairAcrossTheCut) {
  // Flip one whole pair's orientation: every facet it shares with its neighbours in t_1 and t_2
  // is then used twice with the same orientation, and every simplex of it is wrongly oriented
  // (negative at the table's vertex positions), which fails the orientation check.
  ConsistencyReport r;
  std::uint64_t flipped = 0;
  compare(
      [&](ExtractedPiece& p) {
        if (p.step == 1)
          for (auto& s : p.mesh.simplices) std::swap(s[3], s[4]), ++flipped;
      },
      &r);
  EXPECT_GT(r.facets.same_orientation, 0u);
  EXPECT_FALSE(r.find("orientations")->passed) << r.summary();
  EXPECT_GT(r.volumes.wrong, flipped / 2);  // all but the table's vertical simplices
  EXPECT_LE(r.volumes.wrong, flipped);
}

// --- Blocks of pairs (one rank's share of `mpirun tviv validate`) ---

// The stream cut into contiguous blocks at `cuts` (pair indices), each block checked by its own
// StreamingConsistency started after the previous block's last pair (start_after), volumes
// folded in order, findings merged (finish_blocks): the report must be the whole stream's, in
// both facet forms, with `edit` applied to every piece (the defects of the tests above, which
// then sit on a block seam too).
template <class Edit>
void compare_blocks(Edit edit, bool certificate) {
  const TimeSeries s = wavy_series();
  const VolumeContext ctx = volume_context(s, 0, s.step_count() - 1, options().alpha, options().beta);
  const ValidateOptions vo = checks();
  const FacetCheckForm form{certificate ? &test::cube4_table() : nullptr, false, &s};
  std::vector<ExtractedPiece> pieces;
  std::vector<std::uint64_t> first_simplex{0};
  StreamingConsistency whole(ctx, vo, form);
  extract_interval_volume_streaming(s, ExtractTables{&test::cube4_table(), nullptr}, options(),
                                    [&](const ExtractedPiece& p) {
                                      ExtractedPiece q = p;
                                      q.values0 = q.values1 = {};  // read again from the series
                                      edit(q);
                                      whole.add(q);
                                      first_simplex.push_back(first_simplex.back() + q.mesh.simplices.size());
                                      pieces.push_back(std::move(q));
                                    });
  const ConsistencyReport expected = whole.finish();
  const auto nodes = static_cast<SpaceTimeNode>(node_count(*ctx.grid));
  for (const std::vector<std::size_t>& cuts :
       std::vector<std::vector<std::size_t>>{{1}, {2}, {3}, {4}, {1, 3}, {2, 3, 4}}) {
    SCOPED_TRACE("cuts at " + std::to_string(cuts.front()) + (cuts.size() > 1 ? " and more" : ""));
    std::vector<std::size_t> begin{0};
    begin.insert(begin.end(), cuts.begin(), cuts.end());
    begin.push_back(pieces.size());
    std::vector<StreamingPartial> parts;
    std::vector<std::vector<double>> volumes(begin.size() - 1);
    for (std::size_t b = 0; b + 1 < begin.size(); ++b) {
      StreamingConsistency block(ctx, vo, form);
      if (b > 0) {
        const std::size_t prev = begin[b] - 1;
        // The points of the pair before `prev` on prev's earlier step, as a rank carries them.
        SimplexMesh4 carried;
        std::vector<std::uint64_t> ids;
        if (prev > 0) {
          const ExtractedPiece& q = pieces[prev - 1];
          for (std::size_t i = 0; i < q.mesh.points.size(); ++i)
            if (q.mesh.keys[i].a >= static_cast<SpaceTimeNode>(q.step + 1) * nodes) {
              carried.points.push_back(q.mesh.points[i]);
              carried.keys.push_back(q.mesh.keys[i]);
              carried.values.push_back(q.mesh.values[i]);
              ids.push_back(q.first_point + i);
            }
        }
        block.start_after(pieces[prev], first_simplex[prev], carried, ids);
        block.send_volumes_to([&, b](std::span<const double> v) {
          volumes[b].insert(volumes[b].end(), v.begin(), v.end());
        });
      }
      for (std::size_t k = begin[b]; k < begin[b + 1]; ++k) block.add(pieces[k]);
      parts.push_back(block.partial());
    }
    double total = parts.front().volume_counts.total;
    for (const auto& v : volumes)
      for (const double x : v) total += x;
    StreamingConsistency merger(ctx, vo, form);
    const ConsistencyReport got = merger.finish_blocks(parts, total);
    expect_same(expected, got);
  }
}

TEST(ConsistencyStreamBlocks, SameReportAsOneStreamInBothForms) {
  for (const bool certificate : {false, true}) {
    SCOPED_TRACE(certificate ? "certificate" : "exhaustive");
    compare_blocks([](ExtractedPiece&) {}, certificate);
  }
}

TEST(ConsistencyStreamBlocks, CrackAndFlipAtABlockSeamAreReportedAsInOneStream) {
  // Pair 2 loses a simplex with a facet on t_2 (the seam of a cut at 2), pair 1 is flipped
  // (its facets on t_1 and t_2 meet the neighbours with the same orientation).
  auto crack = [](ExtractedPiece& p) {
    if (p.step != 2) return;
    auto& m = p.mesh;
    for (std::size_t s = 0; s < m.simplices.size(); ++s) {
      int on_t2 = 0;
      for (std::uint32_t v : m.simplices[s])
        on_t2 += v >= p.first_point ? m.points[v - p.first_point][3] == 0.4 : 1;
      if (on_t2 >= 4) {
        m.simplices.erase(m.simplices.begin() + static_cast<std::ptrdiff_t>(s));
        m.simplex_cell.erase(m.simplex_cell.begin() + static_cast<std::ptrdiff_t>(s));
        return;
      }
    }
  };
  auto flip = [](ExtractedPiece& p) {
    if (p.step == 1)
      for (auto& s : p.mesh.simplices) std::swap(s[3], s[4]);
  };
  for (const bool certificate : {false, true}) {
    SCOPED_TRACE(certificate ? "certificate" : "exhaustive");
    compare_blocks(crack, certificate);
    compare_blocks(flip, certificate);
  }
}

}  // namespace
}  // namespace tviv
