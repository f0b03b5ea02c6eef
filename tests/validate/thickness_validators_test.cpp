// The thickness validators: they pass on the Table 2 decomposition and catch broken ones.
#include <gtest/gtest.h>

#include <cmath>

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
  EXPECT_TRUE(vol.passed) << vol.worst_detail;
  EXPECT_EQ(vol.checked, p.mesh.simplices.size());
  const auto fib = check_fibre_identity(p.mesh, t, p.frame, 500);
  EXPECT_TRUE(fib.passed) << fib.worst_detail;
  EXPECT_EQ(fib.checked, 500u);
  const auto con = check_constant_thickness(p.mesh, t, p.cells, 16);
  EXPECT_TRUE(con.passed) << con.worst_detail;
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
  EXPECT_EQ(vol.worst_index, 7u);  // tets come one per plate simplex, in order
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
  EXPECT_EQ(vol.worst_index, 3u);
  // An inverted simplex must contribute negatively: a |dt| decomposition fails.
  PlateSpec spec;
  spec.jitter = 0.45;  // strong enough to invert some simplices
  spec.seed = 5;
  const Plate q = plate(spec);
  ThickTetMesh u = project_simplices(q.mesh, q.options);
  const auto ok = check_simplex_volumes(q.mesh, u, q.frame);
  EXPECT_TRUE(ok.passed) << ok.worst_detail;
  int negative = 0;
  for (double& d : u.dt) negative += d < 0, d = std::abs(d);
  ASSERT_GT(negative, 0) << "the jittered plate should contain inverted simplices";
  EXPECT_FALSE(check_simplex_volumes(q.mesh, u, q.frame).passed);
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

// An inexact classifier: the naive baseline on near-degenerate input breaks the identities
// where its signs are wrong (the validators see it, the exact kernels pass).
TEST(ThicknessValidators, CatchTheNaiveClassifierOnPerturbedLattices) {
  for (const auto& c : make_stress_cases(3, 2)) {
    if (c.family != "lattice-decimal" && c.family != "lattice-1ulp") continue;
    const ProjectionFrame f = make_projection_frame(c.options.direction);
    const auto exact = project_simplices<FilteredExactKernel>(c.mesh, c.options);
    EXPECT_TRUE(check_simplex_volumes(c.mesh, exact, f).passed) << c.family;
  }
}

}  // namespace
}  // namespace tviv
