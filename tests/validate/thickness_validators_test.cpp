// The thickness validators: they pass on the Table 2 decomposition and catch broken ones.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "tviv/validate/stress.hpp"
#include "tviv/validate/thickness.hpp"

namespace tviv {
namespace {

struct Plate {
  SimplexMesh4 mesh;
  std::vector<ConstantCell> cells;
  ProjectOptions options;
  ProjectionFrame frame;
};

Plate plate(PlateSpec spec = {}) {
  Plate p;
  std::uint64_t nn = 0;
  p.mesh = make_kuhn_plate(spec, &p.cells, &nn);
  p.options.spatial_node_count = nn;
  p.frame = make_projection_frame(p.options.direction);
  return p;
}

TEST(KuhnPlate, HasTwentyFourPositiveSimplicesPerCellFillingTheCell) {
  PlateSpec spec;
  spec.cells = {2, 1, 1};
  spec.spacing = {0.5, 2, 1};
  spec.times = {0, 3};
  const Plate p = plate(spec);
  ASSERT_EQ(p.mesh.simplices.size(), 48u);
  double total = 0;
  for (const auto& s : p.mesh.simplices) {
    double m[4][4];
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m[r][c] = p.mesh.points[s[r + 1]][c] - p.mesh.points[s[0]][c];
    // Leibniz over the 24 permutations: an independent 4x4 determinant.
    double det = 0;
    int perm[4] = {0, 1, 2, 3};
    do {
      int inv = 0;
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) inv += perm[i] > perm[j];
      det += (inv % 2 ? -1 : 1) * m[0][perm[0]] * m[1][perm[1]] * m[2][perm[2]] * m[3][perm[3]];
    } while (std::next_permutation(perm, perm + 4));
    EXPECT_GT(det, 0);
    total += det / 24;
  }
  EXPECT_DOUBLE_EQ(total, 2 * 0.5 * 2 * 1 * 3);  // the box's 4-volume
}

TEST(ThicknessValidators, PassOnTable2ForThePlate) {
  const Plate p = plate();
  const ThickTetMesh t = project_simplices(p.mesh, p.options);
  EXPECT_TRUE(check_finite(t).passed);
  const auto vol = check_simplex_volumes(p.mesh, t, p.frame);
  EXPECT_TRUE(vol.passed) << vol.worst;
  EXPECT_EQ(vol.checked, p.mesh.simplices.size());
  const auto fib = check_fibre_identity(p.mesh, t, p.frame, 500);
  EXPECT_TRUE(fib.passed) << fib.worst;
  EXPECT_EQ(fib.checked, 500u);
  const auto con = check_constant_thickness(p.mesh, t, p.cells, 16);
  EXPECT_TRUE(con.passed) << con.worst;
  EXPECT_EQ(con.checked, p.cells.size());
  // The done-when figure: the constant plate's summed dt exact to 1e-12 relative.
  EXPECT_LE(con.max_relative_error, 1e-12);
}

TEST(ThicknessValidators, Table1FailsConstantThicknessFibreAndVolume) {
  const Plate p = plate();
  ProjectOptions o = p.options;
  o.decomposition = Decomposition::table1;
  const ThickTetMesh t = project_simplices(p.mesh, o);
  EXPECT_TRUE(check_finite(t).passed);
  const auto con = check_constant_thickness(p.mesh, t, p.cells, 16);
  EXPECT_FALSE(con.passed);
  EXPECT_EQ(con.failures, p.cells.size());
  EXPECT_FALSE(check_fibre_identity(p.mesh, t, p.frame, 200).passed);
  EXPECT_FALSE(check_simplex_volumes(p.mesh, t, p.frame).passed);
}

TEST(ThicknessValidators, CatchADroppedTetrahedron) {
  const Plate p = plate();
  ThickTetMesh t = project_simplices(p.mesh, p.options);
  t.tets.erase(t.tets.begin() + 7);
  t.tet_class.erase(t.tet_class.begin() + 7);
  t.tet_source.erase(t.tet_source.begin() + 7);
  const auto vol = check_simplex_volumes(p.mesh, t, p.frame);
  EXPECT_FALSE(vol.passed);
  EXPECT_EQ(vol.failures, 1u);
  EXPECT_EQ(vol.worst_index, 7);  // tets come one per plate simplex, in order
  // Sampling the whole plate densely enough to land in the dropped tet's shadow.
  EXPECT_FALSE(check_fibre_identity(p.mesh, t, p.frame, 4000).passed);
  EXPECT_FALSE(check_constant_thickness(p.mesh, t, p.cells, 200).passed);
}

TEST(ThicknessValidators, CatchAWrongOrUnsignedDt) {
  const Plate p = plate();
  ThickTetMesh t = project_simplices(p.mesh, p.options);
  const std::size_t r = p.mesh.points.size() + 3;  // the R of simplex 3
  t.dt[r] *= 1.001;
  const auto vol = check_simplex_volumes(p.mesh, t, p.frame);
  EXPECT_FALSE(vol.passed);
  EXPECT_EQ(vol.worst_index, 3);
  // An inverted simplex must contribute negatively: a |dt| decomposition fails.
  PlateSpec spec;
  spec.jitter = 0.45;  // strong enough to invert some simplices
  spec.seed = 5;
  const Plate q = plate(spec);
  ThickTetMesh u = project_simplices(q.mesh, q.options);
  const auto ok = check_simplex_volumes(q.mesh, u, q.frame);
  EXPECT_TRUE(ok.passed) << ok.worst;
  int negative = 0;
  for (double& d : u.dt) negative += d < 0, d = std::abs(d);
  ASSERT_GT(negative, 0) << "the jittered plate should contain inverted simplices";
  EXPECT_FALSE(check_simplex_volumes(q.mesh, u, q.frame).passed);
}

// A jittered one-cell plate seen along an oblique direction: generic simplices (classes 1 and
// 2), each with its own thick vertex R.
Plate oblique_plate() {
  PlateSpec spec;
  spec.cells = {1, 1, 1};
  spec.jitter = 0.2;
  spec.seed = 11;
  Plate p = plate(spec);
  p.options.direction = {0.3, -0.2, 0.15, 1.0};
  p.options.spatial_node_count = 0;
  p.frame = make_projection_frame(p.options.direction);
  return p;
}

// The thick vertex of simplex s in Table 2's layout (the one point after the input points).
std::uint32_t thick_vertex(const SimplexMesh4& mesh, const ThickTetMesh& t, std::uint32_t s) {
  for (std::size_t k = 0; k < t.tets.size(); ++k)
    if (t.tet_source[k] == s)
      for (auto v : t.tets[k])
        if (v >= mesh.points.size()) return v;
  ADD_FAILURE() << "simplex " << s << " has no thick vertex";
  return 0;
}

TEST(ThicknessValidators, ThickVertexPassesOnTable2AndFailsTable1) {
  const Plate p = oblique_plate();
  const ThickTetMesh t = project_simplices(p.mesh, p.options);
  const auto ok = check_thick_vertices(p.mesh, t, p.frame);
  EXPECT_TRUE(ok.passed) << ok.worst;
  EXPECT_EQ(ok.checked, p.mesh.simplices.size());
  ProjectOptions o = p.options;
  o.decomposition = Decomposition::table1;
  const auto t1 = check_thick_vertices(p.mesh, project_simplices(p.mesh, o), p.frame);
  EXPECT_FALSE(t1.passed);
  EXPECT_EQ(t1.failures, p.mesh.simplices.size()) << t1.worst;
}

// R moved to a random wrong place: the volume integral cannot see it (a cone over the shadow's
// closed boundary has the shadow's volume wherever its apex is), the fibre and thick-vertex
// checks do.
TEST(ThicknessValidators, MovedThickVertexPassesSimplexVolumeButNotFibreOrThickVertex) {
  const Plate p = oblique_plate();
  const ThickTetMesh good = project_simplices(p.mesh, p.options);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  int volume_passed = 0;
  const int trials = 8;
  for (int trial = 0; trial < trials; ++trial) {
    ThickTetMesh t = good;
    const std::uint32_t s = static_cast<std::uint32_t>(rng() % p.mesh.simplices.size());
    const std::uint32_t r = thick_vertex(p.mesh, t, s);
    for (auto& c : t.points[r]) c += u(rng);
    volume_passed += check_simplex_volumes(p.mesh, t, p.frame).passed;
    const auto tv = check_thick_vertices(p.mesh, t, p.frame);
    EXPECT_FALSE(tv.passed) << "trial " << trial;
    EXPECT_EQ(tv.worst_index, static_cast<std::int64_t>(s));
    EXPECT_EQ(tv.failures, 1u);
    EXPECT_FALSE(check_fibre_identity(p.mesh, t, p.frame, 20000).passed) << "trial " << trial;
  }
  EXPECT_EQ(volume_passed, trials);  // the blindness this check exists for
}

TEST(ThicknessValidators, FlippedDtSignAndSwappedClassAreCaught) {
  const Plate p = oblique_plate();
  ThickTetMesh t = project_simplices(p.mesh, p.options);
  const std::uint32_t s = 5;
  const std::uint32_t r = thick_vertex(p.mesh, t, s);
  t.dt[r] = -t.dt[r];
  const auto tv = check_thick_vertices(p.mesh, t, p.frame);
  EXPECT_FALSE(tv.passed);
  EXPECT_EQ(tv.worst_index, static_cast<std::int64_t>(s));
  EXPECT_FALSE(check_simplex_volumes(p.mesh, t, p.frame).passed);

  // A class swapped: simplex s decomposed by another sign pattern (one vertex moved to the
  // other side of the Radon partition), with the same R.
  auto projection = classify_simplices(p.mesh, p.options);
  const auto before = projection[s].cls;
  ASSERT_NE(before, ProjectionClass::flat);
  int balance = 0;
  for (auto g : projection[s].sign) balance += g;
  ASSERT_NE(balance, 0);  // classes 1 and 2: one side is larger; move one of its vertices
  int i = 0;
  while (projection[s].sign[i] * balance <= 0) ++i;
  projection[s].sign[i] = static_cast<std::int8_t>(-projection[s].sign[i]);
  projection[s].cls = projection_class_from_signs(projection[s].sign);
  const ThickTetMesh swapped =
      decompose_simplices(p.mesh, p.frame, projection, Decomposition::table2, false);
  const auto vol = check_simplex_volumes(p.mesh, swapped, p.frame);
  EXPECT_FALSE(vol.passed) << projection_class_name(before) << " -> "
                           << projection_class_name(projection[s].cls);
  EXPECT_EQ(vol.worst_index, static_cast<std::int64_t>(s));
  EXPECT_FALSE(check_fibre_identity(p.mesh, swapped, p.frame, 20000).passed);
}

TEST(ThicknessValidators, CatchNonFiniteOutput) {
  const Plate p = plate();
  ThickTetMesh t = project_simplices(p.mesh, p.options);
  t.dt[t.dt.size() - 1] = NAN;
  EXPECT_FALSE(check_finite(t).passed);
  EXPECT_FALSE(check_simplex_volumes(p.mesh, t, p.frame).passed);
  ThickTetMesh u = project_simplices(p.mesh, p.options);
  u.points[0][1] = INFINITY;
  EXPECT_FALSE(check_finite(u).passed);
  u = project_simplices(p.mesh, p.options);
  u.tets[0][2] = static_cast<std::uint32_t>(u.points.size());
  EXPECT_FALSE(check_finite(u).passed);
}

// An inexact classifier: the naive baseline on near-degenerate input gets signs wrong, and the
// disagreements are counted (the test fails if the families stop tripping it); the exact kernel
// passes every validator on the same input. Whether a validator also sees the naive output is
// printed: on these lattices its wrong signs are between degenerate classes whose
// decompositions agree to rounding, so the identities do not catch it.
TEST(ThicknessValidators, CatchTheNaiveClassifierOnPerturbedLattices) {
  std::uint64_t differences = 0;
  int families = 0;
  for (const auto& c : make_stress_cases(3, 2)) {
    if (c.family != "lattice-decimal" && c.family != "lattice-1ulp") continue;
    ++families;
    const ProjectionFrame f = make_projection_frame(c.options.direction);
    ProjectOptions full = c.options;
    full.structural_shortcut = false;
    const auto exact = project_simplices<FilteredExactKernel>(c.mesh, full);
    EXPECT_TRUE(check_simplex_volumes(c.mesh, exact, f).passed) << c.family;
    EXPECT_TRUE(check_fibre_identity(c.mesh, exact, f, 2000).passed) << c.family;
    const auto tv = check_thick_vertices(c.mesh, exact, f);
    EXPECT_TRUE(tv.passed) << c.family << ": " << tv.failures << " of " << tv.checked << "; "
                           << tv.worst;
    const auto naive_classes = classify_simplices<NaiveDoubleKernel>(c.mesh, full);
    const std::uint64_t d =
        count_classification_differences(naive_classes, classify_simplices<FilteredExactKernel>(c.mesh, full));
    differences += d;
    const auto naive = project_simplices<NaiveDoubleKernel>(c.mesh, full);
    std::cout << c.family << ": naive classifier differs on " << d << " of " << c.mesh.simplices.size()
              << " simplices; simplex-volume " << check_simplex_volumes(c.mesh, naive, f).passed
              << ", fibre " << check_fibre_identity(c.mesh, naive, f, 2000).passed << ", thick-vertex "
              << check_thick_vertices(c.mesh, naive, f).passed << " on its output\n";
  }
  EXPECT_EQ(families, 2);
  EXPECT_GT(differences, 0u) << "the families no longer trip the naive classifier";
}

}  // namespace
}  // namespace tviv
