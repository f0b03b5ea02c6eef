// Table validators: generated tables pass, broken tables (flipped, dropped simplex, inconsistent
// facet) fail.
#include <gtest/gtest.h>

#include <map>

#include "test_support.hpp"
#include "tviv/geometry/table_generation.hpp"
#include "tviv/geometry/table_xit.hpp"
#include "tviv/validate/table_checks.hpp"

namespace tviv {
namespace {

using validate::TableCheckReport;

const LookupTable& cube3_interval() {
  static const LookupTable t = generate_table(make_cube(3), TableType::interval);
  return t;
}

void expect_pass(const TableCheckReport& r) { EXPECT_TRUE(r.passed) << r.summary(); }
void expect_fail(const TableCheckReport& r) { EXPECT_FALSE(r.passed) << r.summary(); }

// The case and entry of `t` reflected through axis 0 of the cube (v -> v ^ 1): a valid entry of
// the reflected case, triangulated as the mirror image (so facets differ from the table's own
// placing triangulation where the lexicographic order is not mirror-symmetric).
TableEntry reflected(const Polytope& c, const TableEntry& e) {
  std::map<std::pair<int, int>, int> edge;
  for (int i = 0; i < c.edge_count(); ++i) edge[{c.edges[i][0], c.edges[i][1]}] = i;
  const int E = c.edge_count();
  auto map_code = [&](int code) {
    if (code >= 2 * E) return 2 * E + ((code - 2 * E) ^ 1);
    const int a = c.edges[code / 2][0] ^ 1, b = c.edges[code / 2][1] ^ 1;
    return 2 * edge.at({std::min(a, b), std::max(a, b)}) + code % 2;
  };
  TableEntry r = e;
  const int k = e.simplex_dim + 1;
  for (auto& x : r.vertices) x = static_cast<IsoVertexCode>(map_code(x));
  for (std::size_t s = 0; s < r.simplex_count(); ++s)  // a reflection reverses orientation
    std::swap(r.vertices[s * k], r.vertices[s * k + 1]);
  return r;
}

std::uint64_t reflected_code(const Polytope& c, std::uint64_t code) {
  auto d = case_digits(c, TableType::interval, code);
  std::vector<int> m(d.size());
  for (std::size_t v = 0; v < d.size(); ++v) m[v ^ 1] = d[v];
  return case_code_of(m, TableType::interval);
}

std::uint64_t all_inside_code(const Polytope& c) {
  std::vector<int> d(c.vertex_count(), 1);
  return case_code_of(d, TableType::interval);
}

TEST(TableChecks, Cube3IntervalTablePassesEverything) {
  const LookupTable& t = cube3_interval();
  const auto entries = validate::check_entries(t);
  expect_pass(entries);
  EXPECT_EQ(entries.checked, 6561u);
  EXPECT_GT(entries.counts.at("simplices"), 0u);
  // Vertical simplices exist (edges from below alpha to above beta).
  EXPECT_GT(entries.counts.at("vertical"), 0u);
  expect_pass(validate::check_volumes(t));
  const auto facets = validate::check_facet_consistency(t);
  expect_pass(facets);
  EXPECT_EQ(facets.counts.at("pairings"), 3u);
  const auto q = validate::check_interpolated_quality(t, 4, 7);
  EXPECT_GT(q.counts.at("simplices"), 0u);
  EXPECT_LT(q.fraction, 0.05) << q.summary();
}

TEST(TableChecks, FlippedSimplexFails) {
  LookupTable t = cube3_interval();
  const std::uint64_t code = all_inside_code(t.polytope);
  auto& e = t.entries[code];
  ASSERT_GE(e.simplex_count(), 2u);
  std::swap(e.vertices[0], e.vertices[1]);
  const auto r = validate::check_entries(t);
  expect_fail(r);
  EXPECT_EQ(r.worst_index, static_cast<std::int64_t>(code));
  EXPECT_GT(r.counts.at("inverted"), 0u);
  EXPECT_GT(r.counts.at("bad_orientation"), 0u);
  expect_fail(validate::check_volumes(t));
  // Quality: all simplices of the table flipped is caught with a bound.
  LookupTable all = cube3_interval();
  for (auto& x : all.entries)
    for (std::size_t s = 0; s < x.simplex_count(); ++s) std::swap(x.vertices[s * 4], x.vertices[s * 4 + 1]);
  expect_fail(validate::check_interpolated_quality(all, 1, 1, 0.5));
  expect_pass(validate::check_interpolated_quality(cube3_interval(), 1, 1, 0.5));
}

TEST(TableChecks, DroppedSimplexFails) {
  LookupTable t = cube3_interval();
  const std::uint64_t code = all_inside_code(t.polytope);
  auto& e = t.entries[code];
  e.vertices.resize(e.vertices.size() - 4);
  const auto r = validate::check_entries(t);
  expect_fail(r);
  EXPECT_GT(r.counts.at("stray_boundary"), 0u);
  const auto v = validate::check_volumes(t);
  expect_fail(v);
  EXPECT_EQ(v.worst_index, static_cast<std::int64_t>(code));
  const auto c = validate::compare_tables(cube3_interval(), t);
  expect_fail(c);
  // The volumes read as volumes (a fraction), not as the integers scaled by D! ("D! volume 6").
  EXPECT_EQ(c.summary().find("D!"), std::string::npos) << c.summary();
  EXPECT_EQ(v.summary().find("D!"), std::string::npos) << v.summary();
  EXPECT_NE(v.worst.find("from the entry"), std::string::npos) << v.worst;
}

// A report-only quality check (the default --max-inverted 1) that passes counts the entries with
// an inverted sample, but not as failures: "PASS, 6559 checked, 843 failed" contradicted itself.
TEST(TableChecks, APassingQualityCheckReportsNoFailures) {
  LookupTable all = cube3_interval();
  for (auto& x : all.entries)
    for (std::size_t s = 0; s < x.simplex_count(); ++s) std::swap(x.vertices[s * 4], x.vertices[s * 4 + 1]);
  const auto lenient = validate::check_interpolated_quality(all, 1, 1, 1.0);
  expect_pass(lenient);
  EXPECT_EQ(lenient.failures, 0u) << lenient.summary();
  EXPECT_GT(lenient.counts.at("entries_with_inverted"), 0u) << lenient.summary();
  EXPECT_NE(lenient.summary().find("report only"), std::string::npos) << lenient.summary();
  const auto strict = validate::check_interpolated_quality(all, 1, 1, 0.5);
  expect_fail(strict);
  EXPECT_EQ(strict.failures, strict.counts.at("entries_with_inverted")) << strict.summary();
}

TEST(TableChecks, InconsistentFacetFailsButCompareAgrees) {
  LookupTable t = cube3_interval();
  // Replace every entry by the mirror image of its reflected case's entry: each entry stays a
  // valid interval volume of its own labels, but the facets are triangulated mirror-wise.
  const Polytope& c = t.polytope;
  std::size_t changed = 0;
  for (std::uint64_t code = 0; code < t.entries.size(); ++code) {
    t.entries[code] = reflected(c, cube3_interval().entries[reflected_code(c, code)]);
    if (!(t.entries[code] == cube3_interval().entries[code])) ++changed;
  }
  ASSERT_GT(changed, 0u);
  expect_pass(validate::check_entries(t));
  expect_pass(validate::check_volumes(t));
  // Mixing the two tables: per-entry fine, across facets not.
  LookupTable mixed = cube3_interval();
  for (std::uint64_t code = 0; code < mixed.entries.size(); code += 2) mixed.entries[code] = t.entries[code];
  const auto f = validate::check_facet_consistency(mixed);
  expect_fail(f);
  EXPECT_GT(f.counts.at("mismatched_triangulation"), 0u);
  // compare: same measure and boundary, different triangulation -> agree.
  expect_pass(validate::compare_tables(cube3_interval(), t));
}

bool says(const TableCheckReport& r, const std::string& words) {
  return r.detail.find(words) != std::string::npos;
}

TEST(TableChecks, DeclaredNegativeTableIsCheckedReversed) {
  LookupTable t = cube3_interval();
  reverse_orientation(t);  // every simplex the other way, and declared so (IJK's NegativeOrient)
  ASSERT_EQ(t.orientation, TableOrientation::negative);
  for (const auto& r : {validate::check_entries(t), validate::check_volumes(t),
                        validate::check_facet_consistency(t)}) {
    expect_pass(r);
    EXPECT_TRUE(says(r, "declared negative orientation")) << r.summary();
  }
  EXPECT_LT(validate::check_interpolated_quality(t, 1, 7).fraction, 0.05);
  // One simplex turned back: broken in its declared orientation, named.
  LookupTable one = t;
  const std::uint64_t code = all_inside_code(one.polytope);
  std::swap(one.entries[code].vertices[0], one.entries[code].vertices[1]);
  const auto broken = validate::check_entries(one);
  expect_fail(broken);
  EXPECT_EQ(broken.worst_index, static_cast<std::int64_t>(code));
  // The reversed simplices without the declaration: fails, as a table reversed throughout.
  t.orientation = TableOrientation::undeclared;
  const auto r = validate::check_entries(t);
  expect_fail(r);
  EXPECT_TRUE(says(r, "every simplex is reversed")) << r.summary();
  EXPECT_FALSE(says(broken, "every simplex is reversed")) << broken.summary();
}

TEST(TableChecks, CompareTurnsAnOppositeDeclaredOrientation) {
  const LookupTable square = generate_table(make_cube(2), TableType::interval);  // small: fast
  LookupTable negative = square;
  reverse_orientation(negative);
  auto r = validate::compare_tables(square, negative);
  expect_pass(r);
  EXPECT_EQ(r.counts.at("orientation_reversed"), 1u);
  EXPECT_TRUE(says(r, "orientation opposite")) << r.summary();
  // Negative control: one entry of the reversed copy altered (a simplex flipped) fails, named.
  LookupTable altered = negative;
  const std::uint64_t code = all_inside_code(altered.polytope);
  ASSERT_GE(altered.entries[code].simplex_count(), 2u);
  std::swap(altered.entries[code].vertices[0], altered.entries[code].vertices[1]);
  r = validate::compare_tables(square, altered);
  expect_fail(r);
  EXPECT_EQ(r.failures, 1u);
  EXPECT_EQ(r.worst_index, static_cast<std::int64_t>(code));
  // A file that declares the orientation it does not have: no excuse.
  LookupTable lying = negative;
  lying.orientation = TableOrientation::positive;
  expect_fail(validate::compare_tables(square, lying));
  // Undeclared: the opposite convention found by comparing; with an altered entry it is not.
  LookupTable undeclared = negative;
  undeclared.orientation = TableOrientation::undeclared;
  r = validate::compare_tables(square, undeclared);
  expect_pass(r);
  EXPECT_TRUE(says(r, "found by comparing")) << r.summary();
  altered.orientation = TableOrientation::undeclared;
  expect_fail(validate::compare_tables(square, altered));
}

TEST(TableChecks, IjksPublishedTablePassesInItsDeclaredOrientation) {
  TVIV_REQUIRE_DATA("ijk/ivol.cube.3D.xit");
  LookupTable ijk = read_xit(test::data_file("ijk/ivol.cube.3D.xit"));
  ASSERT_EQ(ijk.orientation, TableOrientation::negative);
  expect_pass(validate::check_entries(ijk));
  expect_pass(validate::check_volumes(ijk));
  auto r = validate::compare_tables(cube3_interval(), ijk);
  expect_pass(r);
  EXPECT_TRUE(says(r, "orientation opposite")) << r.summary();
  // Negative control: a copy with one entry altered (its first simplex flipped) fails, named.
  const std::uint64_t code = all_inside_code(ijk.polytope);
  std::swap(ijk.entries[code].vertices[0], ijk.entries[code].vertices[1]);
  r = validate::compare_tables(cube3_interval(), ijk);
  expect_fail(r);
  EXPECT_EQ(r.failures, 1u);
  EXPECT_EQ(r.worst_index, static_cast<std::int64_t>(code));
}

TEST(TableChecks, Cube4IsosurfaceTablePasses) {
  const LookupTable t = generate_table(make_cube(4), TableType::isosurface);
  ASSERT_EQ(t.entries.size(), 65536u);
  expect_pass(validate::check_entries(t));
  const auto f = validate::check_facet_consistency(t);
  expect_pass(f);
  EXPECT_EQ(f.counts.at("pairings"), 4u);
  // A flipped isosurface simplex is caught.
  LookupTable broken = t;
  for (auto& e : broken.entries)
    if (e.simplex_count() > 3) {
      std::swap(e.vertices[0], e.vertices[1]);
      break;
    }
  expect_fail(validate::check_entries(broken));
}

TEST(TableChecks, PrismAndSimplexTablesPass) {
  const LookupTable prism = generate_table(make_prism(make_simplex(3)), TableType::interval);
  ASSERT_EQ(prism.entries.size(), 6561u);
  expect_pass(validate::check_entries(prism));
  expect_pass(validate::check_volumes(prism));
  expect_pass(validate::check_facet_consistency(prism));
  for (int d = 1; d <= 5; ++d) {
    const Polytope s = make_simplex(d);
    for (TableType type : {TableType::isosurface, TableType::interval}) {
      if (d == 5 && type == TableType::interval) continue;  // 729 5D-hull entries: kept short
      const LookupTable t = generate_table(s, type);
      SCOPED_TRACE(std::to_string(d) + "D simplex " + to_string(type));
      expect_pass(validate::check_entries(t));
      expect_pass(validate::check_volumes(t));
      expect_pass(validate::check_facet_consistency(t));
    }
  }
}

TEST(TableChecks, HullVolumeIndependentOfTables) {
  // Unit-cube corner simplex and the whole cube (coordinates 0/2).
  EXPECT_EQ(validate::hull_volume_times_factorial(3, {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 2}}), 8);
  std::vector<std::vector<int>> cube;
  for (const auto& v : make_cube(3).vertices) cube.push_back(v);
  EXPECT_EQ(validate::hull_volume_times_factorial(3, cube), 48);
  EXPECT_EQ(validate::hull_volume_times_factorial(3, {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}), 0);
}

}  // namespace
}  // namespace tviv
