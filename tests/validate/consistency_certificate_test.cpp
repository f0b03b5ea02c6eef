// The facet certificate (consistency_stream.hpp) against the exhaustive per-facet check: the
// same counts on correct volumes (regular, curvilinear, mirrored curvilinear and tetrahedral
// grids), the same verdict on each broken volume the consistency tests use (a dropped,
// duplicated or flipped simplex, a cell re-triangulated with another vertex order, a crack in
// the step two pairs share, a whole pair flipped, a point duplicated), the same report on
// simplices out of cell order, and a report that is bit-identical at one and two threads.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/validate/consistency.hpp"
#include "tviv/validate/consistency_stream.hpp"
#include "tviv/validate/mutations.hpp"
#include "volume_fixtures.hpp"

namespace tviv {
namespace {

using Edit = std::function<void(ExtractedPiece&)>;

double wavy(const Vec3& p, double t) {
  return std::sin(7 * p[0] + 4 * t) + std::cos(5 * p[1] - t) * p[2];
}

TimeSeries regular_series() {
  return test::series_of(test::box(9, 0.9), {0.0, 0.2, 0.4, 0.6, 0.8}, wavy);
}

// A smoothly warped grid (cells are not parallelepipeds), optionally mirrored in x.
TimeSeries curvilinear_series(double mirror) {
  return test::series_of(test::warped_box(8, 0.9, mirror), {0.0, 0.3, 0.6, 0.9}, wavy);
}

// Cubes of a 7^3 box, each split into 6 tetrahedra along its main diagonal (Kuhn).
TimeSeries tetrahedral_series() {
  return test::series_of(test::kuhn_box(7, 0.9), {0.0, 0.25, 0.5}, wavy);
}

ExtractOptions options() {
  ExtractOptions o;
  o.alpha = -0.3;
  o.beta = 0.4;
  return o;
}

const IntervalTable& table_for(const TimeSeries& s) {
  return cell_kind(s.grid()) == CellKind::Hexahedron ? test::cube4_table() : test::prism_table();
}

// The streamed checks in one form, each piece changed by `edit` first.
ConsistencyReport run(const TimeSeries& s, bool exhaustive, const Edit& edit = {}) {
  const VolumeContext ctx = volume_context(s, 0, s.step_count() - 1, options().alpha, options().beta);
  ValidateOptions vo;
  vo.tetgen = false;
  const IntervalTable& table = table_for(s);
  StreamingConsistency checks(ctx, vo, FacetCheckForm{&table, exhaustive, &s});
  ExtractTables tables;
  (cell_kind(s.grid()) == CellKind::Hexahedron ? tables.cube4 : tables.prism) = &table;
  extract_interval_volume_streaming(s, tables, options(), [&](const ExtractedPiece& p) {
    if (!edit) return checks.add(p);
    ExtractedPiece q = p;
    edit(q);
    checks.add(q);
  });
  return checks.finish();
}

void expect_same_counts(const ConsistencyReport& a, const ConsistencyReport& b) {
  EXPECT_EQ(a.facets.facets, b.facets.facets);
  EXPECT_EQ(a.facets.interior, b.facets.interior);
  EXPECT_EQ(a.facets.on_alpha, b.facets.on_alpha);
  EXPECT_EQ(a.facets.on_beta, b.facets.on_beta);
  EXPECT_EQ(a.facets.on_grid, b.facets.on_grid);
  EXPECT_EQ(a.facets.on_time_start, b.facets.on_time_start);
  EXPECT_EQ(a.facets.on_time_end, b.facets.on_time_end);
  EXPECT_EQ(a.facets.unmatched, b.facets.unmatched);
  EXPECT_EQ(a.facets.same_orientation, b.facets.same_orientation);
  EXPECT_EQ(a.volumes.total, b.volumes.total);
}

void expect_same_on_correct(const TimeSeries& s) {
  const ConsistencyReport fast = run(s, false), full = run(s, true);
  ASSERT_GT(full.simplices, 1000u);
  EXPECT_TRUE(full.find("facets")->passed) << full.summary();
  EXPECT_TRUE(fast.find("facets")->passed) << fast.summary();
  EXPECT_EQ(fast.find("facets")->detail, full.find("facets")->detail);  // the same report
  EXPECT_EQ(fast.find("facets")->checked, full.find("facets")->checked);
  EXPECT_GT(fast.facets.interior, 0u);
  EXPECT_GT(fast.facets.on_alpha + fast.facets.on_beta, 0u);
  expect_same_counts(fast, full);
}

TEST(ConsistencyCertificate, SameCountsAsTheExhaustiveCheckOnARegularGrid) {
  expect_same_on_correct(regular_series());
}

TEST(ConsistencyCertificate, SameCountsOnCurvilinearGridsBothHanded) {
  expect_same_on_correct(curvilinear_series(1.0));
  expect_same_on_correct(curvilinear_series(-1.0));
}

TEST(ConsistencyCertificate, SameCountsWithPlateausAtTheIsovalues) {
  // Values rounded to tenths: many nodes equal alpha (-0.3) or beta (0.4) exactly, so facets
  // with node vertices on the level sets and zero-volume simplices occur.
  const TimeSeries s = test::series_of(test::box(9, 0.9), {0.0, 0.2, 0.4}, [](const Vec3& p, double t) {
    return std::round(10 * wavy(p, t)) / 10;
  });
  expect_same_on_correct(s);
}

TEST(ConsistencyCertificate, SameCountsOnATetrahedralGrid) {
  expect_same_on_correct(tetrahedral_series());
}

// Index of the first simplex of pair `step` all of whose facets are shared (its neighbours
// inside the pair), or of any simplex if none.
std::size_t interior_simplex(const ExtractedPiece& p) {
  SimplexMesh4 m = p.mesh;  // indices are global; sorted_facets only compares them
  const std::vector<int> shared = test::shared_facet_counts(m);
  for (std::size_t s = 0; s < m.simplices.size(); ++s)
    if (shared[s] == 5) return s;
  return m.simplices.size() / 2;
}

// Both forms fail on the broken volume; the exhaustive one is the reference. Returns the
// certificate's report.
ConsistencyReport expect_both_fail(const TimeSeries& s, const Edit& edit, const char* what) {
  SCOPED_TRACE(what);
  const ConsistencyReport fast = run(s, false, edit), full = run(s, true, edit);
  EXPECT_FALSE(full.find("facets")->passed) << full.summary();
  EXPECT_FALSE(fast.find("facets")->passed) << fast.summary();
  EXPECT_GE(fast.find("facets")->worst_cell, 0) << fast.summary();
  return fast;
}

Edit on_pair(std::size_t step, std::function<void(ExtractedPiece&)> f) {
  return [=](ExtractedPiece& p) {
    if (p.step == step) f(p);
  };
}

TEST(ConsistencyCertificate, BrokenVolumesFailInBothForms) {
  for (const TimeSeries& s : {regular_series(), curvilinear_series(-1.0), tetrahedral_series()}) {
    SCOPED_TRACE(grid_kind_name(grid_kind(s.grid())));
    const double t1 = s.time(1);
    expect_both_fail(s, on_pair(1, [](ExtractedPiece& p) {
                       const std::size_t i = interior_simplex(p);
                       p.mesh.simplices.erase(p.mesh.simplices.begin() + static_cast<std::ptrdiff_t>(i));
                       p.mesh.simplex_cell.erase(p.mesh.simplex_cell.begin() + static_cast<std::ptrdiff_t>(i));
                     }),
                     "dropped simplex");
    expect_both_fail(s, on_pair(1, [](ExtractedPiece& p) {
                       const std::size_t i = interior_simplex(p);
                       p.mesh.simplices.push_back(p.mesh.simplices[i]);
                       p.mesh.simplex_cell.push_back(p.mesh.simplex_cell[i]);
                     }),
                     "duplicated simplex (appended)");
    expect_both_fail(s, on_pair(1, [](ExtractedPiece& p) {
                       const std::size_t i = interior_simplex(p);
                       p.mesh.simplices.insert(p.mesh.simplices.begin() + static_cast<std::ptrdiff_t>(i),
                                               p.mesh.simplices[i]);
                       p.mesh.simplex_cell.insert(p.mesh.simplex_cell.begin() + static_cast<std::ptrdiff_t>(i),
                                                  p.mesh.simplex_cell[i]);
                     }),
                     "duplicated simplex (in its cell)");
    expect_both_fail(s, on_pair(1, [](ExtractedPiece& p) {
                       auto& x = p.mesh.simplices[interior_simplex(p)];
                       std::swap(x[0], x[1]);
                     }),
                     "flipped simplex");
    expect_both_fail(s, on_pair(1, [](ExtractedPiece& p) {
                       for (auto& x : p.mesh.simplices) std::swap(x[3], x[4]);
                     }),
                     "a whole pair flipped");
    expect_both_fail(s, on_pair(1, [t1](ExtractedPiece& p) {
                       // Drop the first simplex with a facet in the step it shares with pair 0.
                       auto& m = p.mesh;
                       const double t = t1;
                       for (std::size_t i = 0; i < m.simplices.size(); ++i) {
                         int on = 0;
                         for (std::uint32_t v : m.simplices[i])
                           on += v >= p.first_point ? m.points[v - p.first_point][3] == t : 1;
                         if (on >= 4) {
                           m.simplices.erase(m.simplices.begin() + static_cast<std::ptrdiff_t>(i));
                           m.simplex_cell.erase(m.simplex_cell.begin() + static_cast<std::ptrdiff_t>(i));
                           return;
                         }
                       }
                       ADD_FAILURE() << "no simplex with a facet in the shared step";
                     }),
                     "crack in the step two pairs share");
    const ConsistencyReport dup = expect_both_fail(s, on_pair(s.step_count() - 2, [](ExtractedPiece& p) {
                       // A point given twice, the copy used by one simplex (in the last pair:
                       // a point added earlier would renumber the later pairs).
                       auto& m = p.mesh;
                       const std::size_t i = interior_simplex(p);
                       int q = 0;
                       while (q < 5 && m.simplices[i][static_cast<std::size_t>(q)] < p.first_point) ++q;
                       if (q == 5) {
                         ADD_FAILURE() << "a simplex of carried points only";
                         return;
                       }
                       const std::uint32_t v = m.simplices[i][static_cast<std::size_t>(q)];
                       m.points.push_back(m.points[v - p.first_point]);
                       m.keys.push_back(m.keys[v - p.first_point]);
                       m.values.push_back(m.values[v - p.first_point]);
                       m.simplices[i][static_cast<std::size_t>(q)] =
                           static_cast<std::uint32_t>(p.first_point + m.points.size() - 1);
                     }),
                     "duplicated point");
    EXPECT_NE(dup.find("facets")->worst.find("two points share the vertex key"), std::string::npos)
        << dup.summary();
  }
}

TEST(ConsistencyCertificate, ACellTriangulatedWithAnotherVertexOrderFailsInBothForms) {
  // The mutation works on a whole two-step volume: hand it over as one piece.
  const TimeSeries s = test::series_of(test::box(7), {0.0, 0.5}, [](const Vec3& p, double t) {
    return std::sin(5 * p[0] + 2 * t) + std::cos(4 * p[1]) * p[2] + 0.3 * t;
  });
  const double alpha = 0.1, beta = 0.9;
  ExtractOptions o;
  o.alpha = alpha;
  o.beta = beta;
  const SimplexMesh4 mesh = extract_interval_volume(s, ExtractTables{&test::cube4_table(), nullptr}, o);
  const auto broken = retriangulate_cell_mirrored(mesh, s, alpha, beta, test::cube4_table());
  ASSERT_TRUE(broken);
  const std::vector<double> v0 = s.values(0), v1 = s.values(1);
  const VolumeContext ctx = volume_context(s, 0, 1, alpha, beta);
  ValidateOptions vo;
  vo.tetgen = false;
  for (const SimplexMesh4* m : {&mesh, &broken->mesh})
    for (bool exhaustive : {false, true}) {
      StreamingConsistency checks(ctx, vo, FacetCheckForm{&test::cube4_table(), exhaustive, &s});
      ExtractedPiece piece;
      piece.mesh = *m;
      piece.values0 = v0;
      piece.values1 = v1;
      checks.add(piece);
      const ConsistencyReport r = checks.finish();
      EXPECT_EQ(r.find("facets")->passed, m == &mesh) << (exhaustive ? "exhaustive " : "certificate ")
                                                      << r.summary();
      if (!exhaustive && m != &mesh)  // the certificate names the re-triangulated cell
        EXPECT_EQ(r.find("facets")->worst_cell, broken->cell) << r.summary();
    }
}

// The 4-cube table with one case answered by its x-mirrored case's entry, mapped back: the same
// region, its faces triangulated with another vertex order. A volume extracted with it matches
// its (wrong) table cell for cell, so only the check of the entries' shared faces can see it.
class OneCaseMirrored : public IntervalTable {
 public:
  OneCaseMirrored(const IntervalTable& base, std::uint64_t code, std::uint64_t mirrored_code)
      : base_(base), code_(code) {
    const Polytope& cube = base.polytope();
    std::map<std::array<int, 2>, int> edge_index;
    for (int e = 0; e < cube.edge_count(); ++e) edge_index[cube.edges[static_cast<std::size_t>(e)]] = e;
    const int two_e = 2 * cube.edge_count();
    auto unmirror = [&](int c) {
      if (c >= two_e) return two_e + ((c - two_e) ^ 1);
      const auto e = cube.edges[static_cast<std::size_t>(c / 2)];
      std::array<int, 2> m{e[0] ^ 1, e[1] ^ 1};
      if (m[0] > m[1]) std::swap(m[0], m[1]);
      return 2 * edge_index.at(m) + c % 2;
    };
    auto entry = std::make_shared<TableEntry>(*base.entry(mirrored_code));
    for (auto& c : entry->vertices) c = static_cast<IsoVertexCode>(unmirror(c));
    for (std::size_t s = 0; s + 5 <= entry->vertices.size(); s += 5)
      std::swap(entry->vertices[s + 3], entry->vertices[s + 4]);  // the mirror reverses orientation
    entry_ = entry;
  }
  const Polytope& polytope() const override { return base_.polytope(); }
  std::shared_ptr<const TableEntry> entry(std::uint64_t c) const override {
    return c == code_ ? entry_ : base_.entry(c);
  }
  TableStats stats() const override { return base_.stats(); }

 private:
  const IntervalTable& base_;
  std::uint64_t code_;
  std::shared_ptr<const TableEntry> entry_;
};

TEST(ConsistencyCertificate, ATableWhoseEntriesDisagreeOnASharedFaceFailsInBothForms) {
  const TimeSeries s = test::series_of(test::box(7), {0.0, 0.5}, [](const Vec3& p, double t) {
    return std::sin(5 * p[0] + 2 * t) + std::cos(4 * p[1]) * p[2] + 0.3 * t;
  });
  const double alpha = 0.1, beta = 0.9;
  ExtractOptions o;
  o.alpha = alpha;
  o.beta = beta;
  const SimplexMesh4 mesh = extract_interval_volume(s, ExtractTables{&test::cube4_table(), nullptr}, o);
  const auto broken = retriangulate_cell_mirrored(mesh, s, alpha, beta, test::cube4_table());
  ASSERT_TRUE(broken);
  std::array<std::int64_t, 8> nodes;
  cell_nodes(s.grid(), broken->cell, nodes);
  const std::vector<double> v0 = s.values(0), v1 = s.values(1);
  std::array<double, 16> vals, mirrored;
  for (int v = 0; v < 16; ++v) vals[v] = (v < 8 ? v0 : v1)[static_cast<std::size_t>(nodes[v & 7])];
  for (int v = 0; v < 16; ++v) mirrored[v] = vals[v ^ 1];
  const OneCaseMirrored table(test::cube4_table(), interval_case_code(vals, alpha, beta),
                              interval_case_code(mirrored, alpha, beta));
  const VolumeContext ctx = volume_context(s, 0, 1, alpha, beta);
  ValidateOptions vo;
  vo.tetgen = false;
  for (bool exhaustive : {false, true}) {
    StreamingConsistency checks(ctx, vo, FacetCheckForm{&table, exhaustive, &s});
    extract_interval_volume_streaming(s, ExtractTables{&table, nullptr}, o,
                                      [&](const ExtractedPiece& p) { checks.add(p); });
    const ConsistencyReport r = checks.finish();
    EXPECT_FALSE(r.find("facets")->passed) << (exhaustive ? "exhaustive " : "certificate ") << r.summary();
    EXPECT_GT(r.facets.unmatched, 0u) << r.summary();
    if (!exhaustive) EXPECT_NE(r.find("facets")->worst.find("common face"), std::string::npos) << r.summary();
  }
}

TEST(ConsistencyCertificate, SimplicesOutOfCellOrderGiveTheSameReport) {
  // Extraction writes a pair's simplices cell by cell; another writer need not, and the
  // certificate groups them by cell itself. Reversed, or with one simplex of a cell moved to
  // the end (the cell in two runs), the volume and its facet report are the same.
  const Edit reversed = [](ExtractedPiece& p) {
    std::reverse(p.mesh.simplices.begin(), p.mesh.simplices.end());
    std::reverse(p.mesh.simplex_cell.begin(), p.mesh.simplex_cell.end());
  };
  const Edit split = [](ExtractedPiece& p) {
    auto& m = p.mesh;
    std::size_t i = 0;
    while (i + 1 < m.simplices.size() && m.simplex_cell[i] != m.simplex_cell[i + 1]) ++i;
    ASSERT_LT(i + 1, m.simplices.size()) << "no cell with two simplices";
    std::rotate(m.simplices.begin() + static_cast<std::ptrdiff_t>(i),
                m.simplices.begin() + static_cast<std::ptrdiff_t>(i) + 1, m.simplices.end());
    std::rotate(m.simplex_cell.begin() + static_cast<std::ptrdiff_t>(i),
                m.simplex_cell.begin() + static_cast<std::ptrdiff_t>(i) + 1, m.simplex_cell.end());
  };
  {
    const TimeSeries s = regular_series();  // the grouping does not depend on the grid kind
    const ConsistencyReport reference = run(s, true);
    ASSERT_TRUE(reference.find("facets")->passed) << reference.summary();
    for (const Edit& e : {reversed, split}) {
      const ConsistencyReport r = run(s, false, e);
      EXPECT_TRUE(r.find("facets")->passed) << r.summary();
      EXPECT_EQ(r.find("facets")->detail, reference.find("facets")->detail);
    }
    // Out of order and one simplex flipped: still one cell with two orientations.
    const ConsistencyReport flipped = run(s, false, on_pair(1, [&](ExtractedPiece& p) {
      reversed(p);
      auto& x = p.mesh.simplices[interior_simplex(p)];
      std::swap(x[0], x[1]);
    }));
    EXPECT_FALSE(flipped.find("facets")->passed) << flipped.summary();
  }
}

TEST(ConsistencyCertificate, ReportIsBitIdenticalAtOneAndTwoThreads) {
  const TimeSeries s = regular_series();
  const Edit drop = on_pair(2, [](ExtractedPiece& p) {
    p.mesh.simplices.erase(p.mesh.simplices.begin() + 7);
    p.mesh.simplex_cell.erase(p.mesh.simplex_cell.begin() + 7);
  });
  for (const Edit& e : {Edit{}, drop}) {
    ConsistencyReport one, two;
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
      one = run(s, false, e);
    }
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
      two = run(s, false, e);
    }
    EXPECT_EQ(one.summary(), two.summary());
    for (std::size_t i = 0; i < one.checks.size(); ++i) {
      EXPECT_EQ(one.checks[i].worst, two.checks[i].worst);
      EXPECT_EQ(one.checks[i].worst_index, two.checks[i].worst_index);
      EXPECT_EQ(one.checks[i].worst_cell, two.checks[i].worst_cell);
    }
    expect_same_counts(one, two);
  }
}

// The streamed checks with the certificate (which hands the orientation check what it proved
// about each simplex of a cell that matches its entry, orientation_certified.hpp) against
// check_simplex_orientations on the whole volume (every simplex judged on its own): the same
// verdict, counts, worst offender and total. `table` is both the extraction's and the
// certificate's. Returns the streamed report.
ConsistencyReport expect_orientations_as_whole(const TimeSeries& s, const Edit& edit,
                                               const IntervalTable& table, const char* what) {
  SCOPED_TRACE(what);
  const VolumeContext ctx = volume_context(s, 0, s.step_count() - 1, options().alpha, options().beta);
  ValidateOptions vo;
  vo.tetgen = false;
  StreamingConsistency checks(ctx, vo, FacetCheckForm{&table, false, &s});
  ExtractTables tables;
  (cell_kind(s.grid()) == CellKind::Hexahedron ? tables.cube4 : tables.prism) = &table;
  SimplexMesh4 whole;
  extract_interval_volume_streaming(s, tables, options(), [&](const ExtractedPiece& p) {
    ExtractedPiece q = p;
    if (edit) edit(q);
    checks.add(q);
    append_piece(whole, q);
  });
  const ConsistencyReport r = checks.finish();
  VolumeCounts n;
  const ConsistencyCheck alone = check_simplex_orientations(whole, ctx, &n);
  const ConsistencyCheck* streamed = r.find("orientations");
  EXPECT_GT(whole.simplices.size(), 1000u);
  if (!streamed) {
    ADD_FAILURE() << "no orientation check: " << r.summary();
    return r;
  }
  EXPECT_EQ(streamed->passed, alone.passed) << r.summary();
  EXPECT_EQ(streamed->failures, alone.failures);
  EXPECT_EQ(streamed->detail, alone.detail);
  EXPECT_EQ(streamed->worst, alone.worst);
  EXPECT_EQ(streamed->worst_index, alone.worst_index);
  EXPECT_EQ(streamed->worst_cell, alone.worst_cell);
  EXPECT_EQ(r.volumes.wrong, n.wrong);
  EXPECT_EQ(r.volumes.vertical, n.vertical);
  EXPECT_EQ(r.volumes.total, n.total);  // one determinant per simplex, summed in order
  return r;
}

// The 4-cube table with the simplices of one case's entry reversed (its last two vertices
// swapped): all of them, or only the first. A volume extracted with it is that table applied
// to the data, cell for cell, but those simplices are negative at the table's vertex positions.
class OneCaseFlipped : public IntervalTable {
 public:
  OneCaseFlipped(const IntervalTable& base, std::uint64_t code, bool all) : base_(base), code_(code) {
    auto entry = std::make_shared<TableEntry>(*base.entry(code));
    for (std::size_t s = 0; s + 5 <= entry->vertices.size() && (all || s == 0); s += 5)
      std::swap(entry->vertices[s + 3], entry->vertices[s + 4]);
    entry_ = entry;
  }
  const Polytope& polytope() const override { return base_.polytope(); }
  std::shared_ptr<const TableEntry> entry(std::uint64_t c) const override {
    return c == code_ ? entry_ : base_.entry(c);
  }
  TableStats stats() const override { return base_.stats(); }

 private:
  const IntervalTable& base_;
  std::uint64_t code_;
  std::shared_ptr<const TableEntry> entry_;
};

// The space-time cell of pair `step` with the most simplices.
std::uint64_t busiest_cell(const TimeSeries& s, std::size_t step) {
  std::map<std::uint64_t, int> count;
  extract_interval_volume_streaming(s, ExtractTables{&test::cube4_table(), nullptr}, options(),
                                    [&](const ExtractedPiece& p) {
                                      if (p.step == step)
                                        for (const std::uint64_t c : p.mesh.simplex_cell) ++count[c];
                                    });
  std::uint64_t best = 0;
  int most = 0;
  for (const auto& [c, n] : count)
    if (n > most) best = c, most = n;
  EXPECT_GE(most, 4);
  return best;
}

TEST(ConsistencyCertificate, OrientationsTakenFromTheCertificateAreThoseOfEachSimplex) {
  for (const TimeSeries& s : {regular_series(), curvilinear_series(-1.0), tetrahedral_series()}) {
    SCOPED_TRACE(grid_kind_name(grid_kind(s.grid())));
    const IntervalTable& table = table_for(s);
    EXPECT_TRUE(expect_orientations_as_whole(s, {}, table, "correct").find("orientations")->passed);
    // One simplex flipped: its cell's keys match the entry, but not with one sign, so the
    // certificate proves nothing there and the simplex is judged on its own.
    const ConsistencyReport one = expect_orientations_as_whole(s, on_pair(1, [](ExtractedPiece& p) {
      auto& x = p.mesh.simplices[interior_simplex(p)];
      std::swap(x[3], x[4]);
    }), table, "one simplex of a cell flipped");
    EXPECT_FALSE(one.find("orientations")->passed) << one.summary();
    EXPECT_EQ(one.volumes.wrong, 1u) << one.summary();
    // A whole cell flipped: it matches its entry with the opposite sign, so every simplex of it
    // is certified negative at the table's positions (but the entry's vertical ones).
    std::uint64_t flipped = 0;
    const ConsistencyReport cell = expect_orientations_as_whole(s, on_pair(1, [&](ExtractedPiece& p) {
      const std::uint64_t c = p.mesh.simplex_cell[interior_simplex(p)];
      flipped = 0;
      for (std::size_t i = 0; i < p.mesh.simplices.size(); ++i)
        if (p.mesh.simplex_cell[i] == c) std::swap(p.mesh.simplices[i][3], p.mesh.simplices[i][4]), ++flipped;
    }), table, "one whole cell flipped");
    EXPECT_FALSE(cell.find("orientations")->passed) << cell.summary();
    EXPECT_GE(cell.volumes.wrong, 1u);
    EXPECT_LE(cell.volumes.wrong, flipped);
  }
}

TEST(ConsistencyCertificate, AWronglyOrientedTableEntryFailsTheOrientationsOfMatchingCells) {
  // The volume is the (wrong) table applied to the data, so every cell matches its entry; the
  // orientation check must still see the entry's simplices negative at the table's positions,
  // with all of the entry reversed (the entry's own facets still pair up: the certificate's
  // sign-per-entry path) and with only its first simplex reversed.
  const TimeSeries s = regular_series();
  const std::uint64_t st_cell = busiest_cell(s, 1);
  const std::int64_t cells = cell_count(s.grid());
  const std::vector<std::uint64_t> codes =
      scan_case_codes(s.grid(), s.values(1), s.values(2), options().alpha, options().beta);
  const std::uint64_t code = codes.at(static_cast<std::size_t>(st_cell - static_cast<std::uint64_t>(cells)));
  for (bool all : {true, false}) {
    const OneCaseFlipped table(test::cube4_table(), code, all);
    const ConsistencyReport r =
        expect_orientations_as_whole(s, {}, table, all ? "entry reversed" : "entry's first simplex reversed");
    EXPECT_FALSE(r.find("orientations")->passed) << r.summary();
    EXPECT_GT(r.volumes.wrong, 0u) << r.summary();
  }
}

}  // namespace
}  // namespace tviv
