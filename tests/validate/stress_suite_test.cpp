// The degeneracy stress suite: every family passes every validator, with no NaN or infinity,
// the structural shortcut agreeing with the predicates on every simplex, and the filtered
// classifier agreeing with exact constructions.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <set>

#include "tviv/validate/stress.hpp"

namespace tviv {
namespace {

class StressFamily : public ::testing::TestWithParam<std::size_t> {
 public:
  static const std::vector<StressCase>& cases() {
    static const std::vector<StressCase> c = make_stress_cases(1, 1);
    return c;
  }
};

TEST_P(StressFamily, PassesEveryValidator) {
  const StressCase& c = cases()[GetParam()];
  SCOPED_TRACE(c.family);
  const StressResult r = run_stress_case(c);
  std::cout << c.family << ": " << r.simplices << " simplices -> " << r.tets << " tets; classes";
  for (int k = 0; k < kProjectionClassCount; ++k)
    std::cout << " " << projection_class_name(static_cast<ProjectionClass>(k)) << ":"
              << r.class_count[k];
  std::cout << "; shortcut decided " << r.shortcut_decided << "; naive differs on "
            << r.naive_differences << "; max dt error " << r.max_dt_error << "\n";
  EXPECT_EQ(r.shortcut_differences, 0u);
  EXPECT_EQ(r.exact_differences, 0u);
  for (const auto& rep : r.reports) {
    EXPECT_TRUE(rep.passed) << rep.name << ": " << rep.failures << " failures; worst "
                            << rep.worst;
    EXPECT_GT(rep.checked, 0u) << rep.name;
  }
  if (!c.constant_cells.empty()) EXPECT_TRUE(r.table1_fails_constant);
  EXPECT_TRUE(r.passed);
}

INSTANTIATE_TEST_SUITE_P(All, StressFamily,
                         ::testing::Range<std::size_t>(0, StressFamily::cases().size()),
                         [](const ::testing::TestParamInfo<std::size_t>& info) {
                           std::string n = StressFamily::cases()[info.param].family;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

// What the families are for: the degenerate classes occur where they should.
TEST(StressFamilies, ExerciseTheClassesTheyTarget) {
  auto find = [](const std::string& name) {
    for (const auto& c : StressFamily::cases())
      if (c.family == name) return run_stress_case(c);
    ADD_FAILURE() << name;
    return StressResult{};
  };
  const StressResult classes = find("classes");
  for (int k = 0; k < kProjectionClassCount; ++k) EXPECT_EQ(classes.class_count[k], 1u) << k;
  // Kuhn simplices along t: each has exactly one time step, so one coincident pair: class 5,
  // every one decided by the shortcut.
  const StressResult plate = find("plate");
  EXPECT_EQ(plate.class_count[static_cast<int>(ProjectionClass::c5)], plate.simplices);
  EXPECT_EQ(plate.shortcut_decided, plate.simplices);
  // The lattice has every degenerate class and flat simplices; the naive classifier is exact
  // on small integers but not on decimal lattices.
  const StressResult lattice = find("lattice");
  for (int k = 0; k < kProjectionClassCount; ++k) EXPECT_GT(lattice.class_count[k], 0u) << k;
  EXPECT_GT(find("lattice-decimal").naive_differences, 0u);
  // 1-ulp perturbation: the keys still name coincident nodes but the coordinates differ; the
  // shortcut must decline, and the predicates see slivers instead of class 5.
  const StressResult ulp = find("plate-1ulp");
  EXPECT_LT(ulp.shortcut_decided, ulp.simplices);
  EXPECT_LT(ulp.class_count[static_cast<int>(ProjectionClass::c5)], ulp.simplices);
}

}  // namespace
}  // namespace tviv

namespace tviv {
namespace {

class ExtractionStressFamily : public ::testing::TestWithParam<std::size_t> {
 public:
  static const std::vector<StressCase>& cases() {
    static const std::vector<StressCase> c = make_extraction_stress_cases(1, 1);
    return c;
  }
};

TEST_P(ExtractionStressFamily, PassesEveryValidator) {
  const StressCase& c = cases()[GetParam()];
  SCOPED_TRACE(c.family);
  ASSERT_GT(c.mesh.simplices.size(), 0u);
  const StressResult r = run_stress_case(c);
  std::cout << c.family << ": " << r.simplices << " simplices -> " << r.tets << " tets ("
            << static_cast<double>(r.tets) / static_cast<double>(r.simplices)
            << " per simplex); classes";
  for (int k = 0; k < kProjectionClassCount; ++k)
    std::cout << " " << projection_class_name(static_cast<ProjectionClass>(k)) << ":"
              << r.class_count[k];
  std::cout << "; shortcut decided " << r.shortcut_decided << "; naive differs on "
            << r.naive_differences << "; constant cells " << c.constant_cells.size() << "\n";
  EXPECT_EQ(r.shortcut_differences, 0u);
  EXPECT_EQ(r.exact_differences, 0u);
  for (const auto& rep : r.reports)
    EXPECT_TRUE(rep.passed) << rep.name << ": " << rep.failures << " failures; worst "
                            << rep.worst;
  if (!c.constant_cells.empty()) EXPECT_TRUE(r.table1_fails_constant);
  if (c.linear) EXPECT_TRUE(r.table1_fails_linear);
  EXPECT_TRUE(r.passed);
}

INSTANTIATE_TEST_SUITE_P(All, ExtractionStressFamily,
                         ::testing::Range<std::size_t>(0, ExtractionStressFamily::cases().size()),
                         [](const ::testing::TestParamInfo<std::size_t>& info) {
                           std::string n = ExtractionStressFamily::cases()[info.param].family;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

// The constant plate through extraction: every cell is inside, summed dt = t1 - t0 to 1e-12.
TEST(ExtractionStress, ConstantPlateIsExactToOneInTenToTheTwelve) {
  for (const auto& c : ExtractionStressFamily::cases()) {
    if (c.family != "extract-constant-plate") continue;
    ASSERT_FALSE(c.constant_cells.empty());
    const ThickTetMesh t = project_simplices(c.mesh, c.options);
    const auto r = check_constant_thickness(c.mesh, t, c.constant_cells, 32);
    EXPECT_TRUE(r.passed) << r.worst;
    EXPECT_LE(r.max_relative_error, 1e-12);
    EXPECT_EQ(r.checked, c.constant_cells.size());
    return;
  }
  FAIL() << "no extract-constant-plate family";
}

// The linear family through the linear-thickness check: it meets every crossed cell (many table
// entries), passes on Table 2, fails on Table 1, and catches one tetrahedron dropped from a
// partly inside cell, where the constant-thickness check (all-inside cells only) is blind.
TEST(ExtractionStress, LinearThicknessMeetsEveryCrossedCellAndCatchesADrop) {
  const StressCase* lin = nullptr;
  for (const auto& c : ExtractionStressFamily::cases())
    if (c.family == "extract-linear") lin = &c;
  ASSERT_NE(lin, nullptr);
  ASSERT_TRUE(lin->linear);
  const ThickTetMesh t = project_simplices(lin->mesh, lin->options);
  const auto ok = check_linear_thickness(lin->mesh, t, *lin->linear, 8);
  EXPECT_TRUE(ok.passed) << ok.worst;
  std::set<std::uint64_t> crossed(lin->mesh.simplex_cell.begin(), lin->mesh.simplex_cell.end());
  EXPECT_GT(crossed.size(), 2 * lin->constant_cells.size());  // far more than the inside cells
  EXPECT_GE(ok.checked + ok.skipped_items, crossed.size() - 1);     // cells with no tets: flat ones only

  ProjectOptions o1 = lin->options;
  o1.decomposition = Decomposition::table1;
  EXPECT_FALSE(check_linear_thickness(lin->mesh, project_simplices(lin->mesh, o1), *lin->linear, 8).passed);

  // The largest tet of a partly inside cell.
  std::set<std::uint64_t> inside;
  for (const auto& c : lin->constant_cells) inside.insert(c.cell);
  std::size_t drop = t.tets.size();
  double largest = 0;
  for (std::size_t k = 0; k < t.tets.size(); ++k) {
    if (inside.count(lin->mesh.simplex_cell[t.tet_source[k]])) continue;
    const auto& q = t.tets[k];
    const auto &a = t.points[q[0]], &b = t.points[q[1]], &c = t.points[q[2]], &d = t.points[q[3]];
    const double v = std::abs((b[0] - a[0]) * ((c[1] - a[1]) * (d[2] - a[2]) - (c[2] - a[2]) * (d[1] - a[1])) -
                              (b[1] - a[1]) * ((c[0] - a[0]) * (d[2] - a[2]) - (c[2] - a[2]) * (d[0] - a[0])) +
                              (b[2] - a[2]) * ((c[0] - a[0]) * (d[1] - a[1]) - (c[1] - a[1]) * (d[0] - a[0])));
    double dt = 0;
    for (auto i : q) dt += std::abs(t.dt[i]);
    if (v * dt > largest) largest = v * dt, drop = k;
  }
  ASSERT_LT(drop, t.tets.size());
  const std::uint64_t cell = lin->mesh.simplex_cell[t.tet_source[drop]];
  ThickTetMesh dropped = t;
  dropped.tets.erase(dropped.tets.begin() + static_cast<std::ptrdiff_t>(drop));
  dropped.tet_class.erase(dropped.tet_class.begin() + static_cast<std::ptrdiff_t>(drop));
  dropped.tet_source.erase(dropped.tet_source.begin() + static_cast<std::ptrdiff_t>(drop));
  EXPECT_TRUE(check_constant_thickness(lin->mesh, dropped, lin->constant_cells, 200).passed);
  const auto bad = check_linear_thickness(lin->mesh, dropped, *lin->linear, 200);
  EXPECT_FALSE(bad.passed);
  EXPECT_EQ(bad.worst_index, static_cast<std::int64_t>(cell)) << bad.worst;
}

TEST(ExtractionStress, LinearFibreLengthClosedForm) {
  LinearField f{{1, 0, 0, 2}, 0, 1, 3, {0, 1}, 1};
  // f = x + 2t on [0, 1]: at x = 0, t in [0.5, 1]; at x = 2, t in [0, 0.5]; at x = 4, none.
  EXPECT_DOUBLE_EQ(linear_fibre_length(f, {0, 0, 0}, 0, 1), 0.5);
  EXPECT_DOUBLE_EQ(linear_fibre_length(f, {2, 0, 0}, 0, 1), 0.5);
  EXPECT_DOUBLE_EQ(linear_fibre_length(f, {0.5, 0, 0}, 0, 1), 0.75);
  EXPECT_DOUBLE_EQ(linear_fibre_length(f, {4, 0, 0}, 0, 1), 0.0);
  f.gradient = {1, 0, 0, -2};  // decreasing in t: f = x - 2t, x = 2: t in [0, 0.5]
  EXPECT_DOUBLE_EQ(linear_fibre_length(f, {2, 0, 0}, 0, 1), 0.5);
  f.gradient = {1, 0, 0, 0};  // constant in t: all or nothing
  EXPECT_DOUBLE_EQ(linear_fibre_length(f, {2, 0, 0}, 0, 1), 1.0);
  EXPECT_DOUBLE_EQ(linear_fibre_length(f, {3.5, 0, 0}, 0, 1), 0.0);
}

}  // namespace
}  // namespace tviv
