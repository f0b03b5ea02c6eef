// Classification and decomposition of projected 4-simplices, run once for every kernel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

#include "tviv/core/error.hpp"
#include "tviv/geometry/project.hpp"

namespace tviv {
namespace {

using P4 = std::array<double, 4>;
using Simplex = std::array<P4, 5>;

// Independent references, written out here rather than taken from the library.
double det4(const std::array<std::array<double, 4>, 4>& m) {
  double d = 0;
  for (int c = 0; c < 4; ++c) {
    double a[3][3];
    for (int r = 1; r < 4; ++r)
      for (int k = 0, kk = 0; k < 4; ++k)
        if (k != c) a[r - 1][kk++] = m[r][k];
    const double m3 = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                      a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                      a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    d += (c % 2 ? -1.0 : 1.0) * m[0][c] * m3;
  }
  return d;
}
double volume4(const Simplex& p) {
  std::array<std::array<double, 4>, 4> m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[r][c] = p[r + 1][c] - p[0][c];
  return det4(m) / 24.0;
}
double volume3(const std::array<double, 3>& a, const std::array<double, 3>& b,
               const std::array<double, 3>& c, const std::array<double, 3>& d) {
  const double m[3][3] = {{b[0] - a[0], b[1] - a[1], b[2] - a[2]},
                          {c[0] - a[0], c[1] - a[1], c[2] - a[2]},
                          {d[0] - a[0], d[1] - a[1], d[2] - a[2]}};
  return (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
          m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
          m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])) /
         6.0;
}

SimplexMesh4 mesh_of(const Simplex& p) {
  SimplexMesh4 m;
  for (const auto& q : p) m.points.push_back(q);
  m.keys.resize(5);
  m.values.assign(5, 0.0);
  m.simplices.push_back({0, 1, 2, 3, 4});
  m.simplex_cell.push_back(0);
  return m;
}

struct HandCase {
  const char* name;
  Simplex p;
  ProjectionClass cls;
  std::array<double, 3> radon;
  double abs_dt;
};

// One simplex per class, with R and the fibre length at R worked out by hand.
std::vector<HandCase> hand_cases() {
  return {
      {"class5", {{{0, 0, 0, 0}, {0, 0, 0, 1}, {1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}},
       ProjectionClass::c5, {0, 0, 0}, 1.0},
      {"class2", {{{0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0.25, 0.25, 0.25, 1}}},
       ProjectionClass::c2, {0.25, 0.25, 0.25}, 1.0},
      // segment (0,0,0)-(1,1,1) at t = 0 crosses triangle x+y+z = 1.5 at t = 2 in (.5,.5,.5)
      {"class1",
       {{{0, 0, 0, 0}, {1.5, 0, 0, 2}, {0, 1.5, 0, 2}, {1, 1, 1, 0}, {0, 0, 1.5, 2}}},
       ProjectionClass::c1, {0.5, 0.5, 0.5}, 2.0},
      // diagonals (0,0,0)-(2,2,0) at t = 0 and (2,0,0)-(0,2,0) at t = 1 cross at (1,1,0)
      {"class3a", {{{0, 0, 0, 0}, {2, 0, 0, 1}, {2, 2, 0, 0}, {0, 0, 1, 0}, {0, 2, 0, 1}}},
       ProjectionClass::c3a, {1, 1, 0}, 1.0},
      // (1,1,0) at t = 3 inside triangle (0,0,0) (3,0,0) (0,3,0) at t = 0
      {"class3b", {{{0, 0, 0, 0}, {1, 1, 0, 3}, {3, 0, 0, 0}, {0, 3, 0, 0}, {0, 0, 1, 0}}},
       ProjectionClass::c3b, {1, 1, 0}, 3.0},
      // (1,0,0) at t = 0.5 on segment (0,0,0)-(2,0,0) at t = 0 and t = 2: fibre 1 - 0.5
      {"class4", {{{1, 0, 0, 0.5}, {0, 0, 0, 0}, {0, 1, 0, 0}, {2, 0, 0, 2}, {0, 0, 1, 0}}},
       ProjectionClass::c4, {1, 0, 0}, 0.5},
      {"flat", {{{0, 0, 0, 0}, {1, 0, 0, 1}, {0, 1, 0, 2}, {1, 1, 0, 0}, {3, 1, 0, 1}}},
       ProjectionClass::flat, {0, 0, 0}, 0.0},
  };
}

template <class K>
class ProjectKernelTest : public ::testing::Test {};
using Kernels = ::testing::Types<FilteredExactKernel, CgalFilteredKernel, ExactConstructionsKernel,
                                 NaiveDoubleKernel>;
TYPED_TEST_SUITE(ProjectKernelTest, Kernels);

// The hand cases have small dyadic coordinates, where even the naive determinant is exact.
TYPED_TEST(ProjectKernelTest, HandCasesGiveClassRadonPointAndFibre) {
  const ProjectionFrame frame = make_projection_frame({0, 0, 0, 1});
  for (const auto& hc : hand_cases()) {
    SCOPED_TRACE(hc.name);
    const SimplexProjection r = project_simplex<TypeParam>(hc.p, frame);
    EXPECT_EQ(r.cls, hc.cls);
    if (hc.cls == ProjectionClass::flat) continue;
    for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(r.radon_point[c], hc.radon[c]);
    EXPECT_DOUBLE_EQ(std::abs(r.dt), hc.abs_dt);
    // The fibre sign is the 4-simplex's orientation.
    EXPECT_EQ(r.dt > 0, volume4(hc.p) > 0);
  }
}

// Relabelling the vertices keeps the class and R, and flips dt with the permutation's parity.
TYPED_TEST(ProjectKernelTest, VertexPermutationsKeepClassAndFlipDtWithParity) {
  const ProjectionFrame frame = make_projection_frame({0, 0, 0, 1});
  std::array<int, 5> perm{0, 1, 2, 3, 4};
  for (const auto& hc : hand_cases()) {
    SCOPED_TRACE(hc.name);
    const SimplexProjection base = project_simplex<TypeParam>(hc.p, frame);
    std::sort(perm.begin(), perm.end());
    do {
      Simplex q;
      for (int k = 0; k < 5; ++k) q[k] = hc.p[perm[k]];
      int inversions = 0;
      for (int i = 0; i < 5; ++i)
        for (int j = i + 1; j < 5; ++j) inversions += perm[i] > perm[j];
      const SimplexProjection r = project_simplex<TypeParam>(q, frame);
      ASSERT_EQ(r.cls, base.cls);
      if (r.cls == ProjectionClass::flat) continue;
      for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(r.radon_point[c], base.radon_point[c]);
      EXPECT_DOUBLE_EQ(r.dt, inversions % 2 ? -base.dt : base.dt);
    } while (std::next_permutation(perm.begin(), perm.end()));
  }
}

// Table 2: the class's number of tetrahedra, all positively oriented, tiling the shadow (the
// same volume as Table 1's triangulation), and integrating dt to the 4-volume.
TYPED_TEST(ProjectKernelTest, DecompositionTilesShadowAndIntegratesToFourVolume) {
  for (const auto& hc : hand_cases()) {
    SCOPED_TRACE(hc.name);
    const SimplexMesh4 mesh = mesh_of(hc.p);
    const ThickTetMesh t2 = project_simplices<TypeParam>(mesh, {});
    ProjectOptions o1;
    o1.decomposition = Decomposition::table1;
    const ThickTetMesh t1 = project_simplices<TypeParam>(mesh, o1);
    EXPECT_EQ(static_cast<int>(t2.tets.size()), table2_tet_count(hc.cls));
    EXPECT_EQ(static_cast<int>(t1.tets.size()), table1_tet_count(hc.cls));
    double v2 = 0, v1 = 0, integral = 0;
    for (const auto& tet : t2.tets) {
      const double v = volume3(t2.points[tet[0]], t2.points[tet[1]], t2.points[tet[2]],
                               t2.points[tet[3]]);
      EXPECT_GT(v, 0.0);
      v2 += v;
      integral += v * (t2.dt[tet[0]] + t2.dt[tet[1]] + t2.dt[tet[2]] + t2.dt[tet[3]]) / 4.0;
    }
    for (const auto& tet : t1.tets) {
      const double v = volume3(t1.points[tet[0]], t1.points[tet[1]], t1.points[tet[2]],
                               t1.points[tet[3]]);
      EXPECT_GT(v, 0.0);
      v1 += v;
      for (auto i : tet) EXPECT_EQ(t1.dt[i], 1.0);
    }
    EXPECT_NEAR(v2, v1, 1e-14);
    EXPECT_NEAR(integral, volume4(hc.p), 1e-14);
    for (auto c : t2.tet_class) EXPECT_EQ(c, static_cast<std::uint8_t>(hc.cls));
  }
}

Simplex random_simplex(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Simplex p;
  for (auto& q : p)
    for (auto& c : q) c = u(rng);
  return p;
}

// Random general directions: dt(R) x vol(shadow) / 4 = |4-volume| (DESIGN section 3).
TYPED_TEST(ProjectKernelTest, AnyDirectionSatisfiesTheVolumeIdentity) {
  std::mt19937_64 rng(7);
  const std::array<std::array<double, 4>, 4> dirs{
      {{0, 0, 0, 1}, {1, 1, 1, 1}, {0.3, -2, 0.1, 0.7}, {0, 0, -1, 0}}};
  for (const auto& d : dirs) {
    ProjectOptions o;
    o.direction = d;
    for (int n = 0; n < 200; ++n) {
      const Simplex p = random_simplex(rng);
      const ThickTetMesh t = project_simplices<TypeParam>(mesh_of(p), o);
      double integral = 0;
      for (const auto& tet : t.tets)
        integral += volume3(t.points[tet[0]], t.points[tet[1]], t.points[tet[2]],
                            t.points[tet[3]]) *
                    (t.dt[tet[0]] + t.dt[tet[1]] + t.dt[tet[2]] + t.dt[tet[3]]) / 4.0;
      // Random simplices in [-1,1]^4 with well-separated points: rounding ~1e-15; 1e-11 leaves
      // room for the occasional thin one and still catches any wrong tetrahedron.
      EXPECT_NEAR(integral, volume4(p), 1e-11) << "direction " << d[0] << "," << d[1] << ","
                                               << d[2] << "," << d[3];
    }
  }
}

TEST(ProjectExactness, FilteredAgreesWithExactConstructionsOnRandomSimplices) {
  std::mt19937_64 rng(11);
  const ProjectionFrame frame = make_projection_frame({0, 0, 0, 1});
  for (int n = 0; n < 2000; ++n) {
    const Simplex p = random_simplex(rng);
    const auto f = project_simplex<FilteredExactKernel>(p, frame);
    const auto e = project_simplex<ExactConstructionsKernel>(p, frame);
    ASSERT_EQ(f.cls, e.cls);
    ASSERT_EQ(f.sign, e.sign);
    // dt from double determinants: relative error a few ulps times the conditioning.
    EXPECT_NEAR(f.dt, e.dt, 1e-9 * std::max(1.0, std::abs(e.dt)));
  }
}

// Near-degenerate input: lattice configurations that are coplanar, collinear or coincident,
// perturbed by one ulp. Exact predicates agree with each other; the naive determinant does not.
TEST(ProjectExactness, NaiveMisclassifiesOnePerturbedDegenerateInputs) {
  std::mt19937_64 rng(3);
  const ProjectionFrame frame = make_projection_frame({0, 0, 0, 1});
  std::uniform_int_distribution<int> coord(0, 2), pick(0, 4), axis(0, 2);
  int naive_wrong = 0, n = 0;
  for (; n < 5000; ++n) {
    Simplex p;
    for (auto& q : p) {
      for (int c = 0; c < 3; ++c) q[c] = 0.1 * coord(rng);  // 0.1 is not dyadic: rounding
      q[3] = coord(rng);
    }
    p[pick(rng)][axis(rng)] = std::nextafter(p[pick(rng)][axis(rng)], 1.0);
    const auto f = project_simplex<FilteredExactKernel>(p, frame);
    const auto e = project_simplex<ExactConstructionsKernel>(p, frame);
    const auto v = project_simplex<NaiveDoubleKernel>(p, frame);
    const auto c = project_simplex<CgalFilteredKernel>(p, frame);
    ASSERT_EQ(f.sign, e.sign);
    ASSERT_EQ(c.sign, e.sign);
    naive_wrong += v.sign != f.sign;
  }
  EXPECT_GT(naive_wrong, 0) << "the naive baseline should fail on some of " << n;
}

TEST(ProjectionFrame, IsOrthonormalAndPositivelyOriented) {
  const std::array<std::array<double, 4>, 6> dirs{
      {{0, 0, 0, 1}, {0, 0, 0, -3}, {1, 0, 0, 0}, {1, 1, 0, 0}, {1, 2, 3, 4}, {-1, 0, 1e-300, 0}}};
  for (const auto& d : dirs) {
    const ProjectionFrame f = make_projection_frame(d);
    std::array<std::array<double, 4>, 4> m{f.basis[0], f.basis[1], f.basis[2], f.direction};
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        double dot = 0;
        for (int k = 0; k < 4; ++k) dot += m[i][k] * m[j][k];
        EXPECT_NEAR(dot, i == j ? 1.0 : 0.0, 1e-15);
      }
    EXPECT_NEAR(det4(m), 1.0, 1e-15);
    double along = 0, norm = 0;
    for (int k = 0; k < 4; ++k) along += f.direction[k] * d[k], norm += d[k] * d[k];
    EXPECT_NEAR(along, std::sqrt(norm), 1e-12 * std::sqrt(norm));
  }
  // Along t, x, y and z are kept bit for bit.
  const ProjectionFrame t = make_projection_frame({0, 0, 0, 2});
  EXPECT_TRUE(t.along_t());
  const std::array<double, 4> p{0.1, 1e300, -3e-310, 5};
  EXPECT_EQ(t.project(p), (std::array<double, 3>{0.1, 1e300, -3e-310}));
  EXPECT_EQ(t.along(p), 5.0);
}

TEST(ProjectionFrame, RejectsZeroAndNonFiniteDirections) {
  EXPECT_THROW(make_projection_frame({0, 0, 0, 0}), InputError);
  EXPECT_THROW(make_projection_frame({0, NAN, 0, 1}), InputError);
  EXPECT_THROW(make_projection_frame({0, INFINITY, 0, 1}), InputError);
  EXPECT_THROW(make_projection_frame({1e-200, 0, 1e-200, 0}), InputError);  // norm underflows
}

TEST(ProjectInput, RejectsNaNCoordinatesAndBadIndices) {
  Simplex p = hand_cases()[0].p;
  p[2][1] = NAN;
  EXPECT_THROW(project_simplices(mesh_of(p), {}), InputError);
  SimplexMesh4 m = mesh_of(hand_cases()[0].p);
  m.simplices[0][3] = 9;
  EXPECT_THROW(project_simplices(m, {}), InputError);
}

// The shortcut decides coincident pairs from keys; it must agree with the predicates.
TEST(ProjectShortcut, DecidesCoincidentPairsLikeThePredicates) {
  // Two spatial nodes (0 and 1) at steps 0 and 1 with node_count 10, plus spatial-edge points.
  SimplexMesh4 m;
  auto add = [&](P4 p, VertexKey k) {
    m.points.push_back(p);
    m.keys.push_back(k);
    m.values.push_back(0);
  };
  add({0, 0, 0, 0}, {0, 0, 0});     // node 0 at step 0
  add({0, 0, 0, 1}, {10, 10, 0});   // node 0 at step 1
  add({0, 0, 0, 0.4}, {0, 10, 1});  // on time edge of node 0
  add({1, 0, 0, 0}, {1, 1, 0});     // node 1
  add({0, 1, 0, 0}, {2, 2, 0});
  add({0, 0, 1, 0}, {3, 3, 0});
  add({0.5, 0.5, 0, 1}, {11, 14, 0});  // a spatial edge at step 1
  add({1, 0, 0, 1}, {11, 11, 0});      // node 1 at step 1
  m.simplices = {{0, 1, 3, 4, 5}, {3, 0, 4, 1, 5}, {0, 2, 3, 4, 5}, {0, 1, 2, 3, 4},
                 {0, 1, 3, 7, 4}, {0, 1, 6, 3, 4}, {3, 4, 5, 6, 0}};
  m.simplex_cell.assign(m.simplices.size(), 0);
  ProjectOptions with, without;
  with.spatial_node_count = 10;
  without.structural_shortcut = false;
  ProjectStats st;
  const auto a = classify_simplices<FilteredExactKernel>(m, with, &st);
  const auto b = classify_simplices<FilteredExactKernel>(m, without);
  EXPECT_EQ(count_classification_differences(a, b), 0u);
  for (std::size_t s = 0; s < a.size(); ++s) {
    if (a[s].cls == ProjectionClass::flat) continue;
    EXPECT_EQ(a[s].radon_point, b[s].radon_point) << s;
    EXPECT_EQ(a[s].dt, b[s].dt) << s;
    EXPECT_EQ(a[s].t_mid, b[s].t_mid) << s;
  }
  EXPECT_EQ(a[0].cls, ProjectionClass::c5);
  EXPECT_EQ(a[3].cls, ProjectionClass::flat);  // a coincident triple
  EXPECT_EQ(a[4].cls, ProjectionClass::flat);  // two coincident pairs
  EXPECT_EQ(st.shortcut_decided, 6u);
  EXPECT_FALSE(a[6].from_shortcut);
  // Keys that promise a coincidence the coordinates do not keep are rejected, not trusted.
  m.points[1] = {1e-300, 1e-300, 1e-300, 1};  // now strictly inside tet 0 3 4 5
  ProjectStats st2;
  const auto c = classify_simplices<FilteredExactKernel>(m, with, &st2);
  const auto d = classify_simplices<FilteredExactKernel>(m, without);
  EXPECT_EQ(count_classification_differences(c, d), 0u);
  EXPECT_GT(st2.shortcut_rejected, 0u);
  EXPECT_EQ(c[0].cls, ProjectionClass::c2);
}

}  // namespace
}  // namespace tviv

#include <tbb/global_control.h>

namespace tviv {
namespace {

// Same input, bit-identical output at any thread count (each simplex is handled on its own and
// the output is laid out by prefix sums).
TEST(ProjectDeterminism, OutputIsBitIdenticalAtOneAndTwoThreads) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SimplexMesh4 m;
  for (int i = 0; i < 3000; ++i) {
    m.points.push_back({u(rng), u(rng), u(rng), u(rng)});
    m.keys.push_back({static_cast<SpaceTimeNode>(i), static_cast<SpaceTimeNode>(i), 0});
    m.values.push_back(0);
  }
  std::uniform_int_distribution<std::uint32_t> pick(0, 2999);
  for (int s = 0; s < 60000; ++s) {
    m.simplices.push_back({pick(rng), pick(rng), pick(rng), pick(rng), pick(rng)});
    m.simplex_cell.push_back(static_cast<std::uint64_t>(s));
  }
  ProjectOptions serial;
  serial.parallel = false;
  const ThickTetMesh a = project_simplices(m, serial);
  ThickTetMesh b;
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    b = project_simplices(m, {});
  }
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_EQ(a.tets, b.tets);
  EXPECT_EQ(a.tet_class, b.tet_class);
  EXPECT_EQ(a.tet_source, b.tet_source);
  EXPECT_GT(a.tets.size(), 0u);
}

// Random 4-simplices over `points` random points (every class, flat ones too).
SimplexMesh4 random_simplices(std::uint64_t seed, int points, int simplices, bool values) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SimplexMesh4 m;
  for (int i = 0; i < points; ++i) {
    m.points.push_back({u(rng), u(rng), u(rng), u(rng)});
    m.keys.push_back({static_cast<SpaceTimeNode>(i), static_cast<SpaceTimeNode>(i), 0});
    if (values) m.values.push_back(u(rng));
  }
  std::uniform_int_distribution<std::uint32_t> pick(0, static_cast<std::uint32_t>(points - 1));
  for (int s = 0; s < simplices; ++s) {
    m.simplices.push_back({pick(rng), pick(rng), pick(rng), pick(rng), pick(rng)});
    m.simplex_cell.push_back(static_cast<std::uint64_t>(s));
  }
  return m;
}

void expect_same_tets(const ThickTetMesh& a, const ThickTetMesh& b, const std::string& what) {
  EXPECT_EQ(a.origin, b.origin) << what;
  EXPECT_EQ(a.points, b.points) << what;
  EXPECT_EQ(a.t, b.t) << what;
  EXPECT_EQ(a.dt, b.dt) << what;
  EXPECT_EQ(a.f, b.f) << what;
  EXPECT_EQ(a.tets, b.tets) << what;
  EXPECT_EQ(a.tet_class, b.tet_class) << what;
  EXPECT_EQ(a.tet_source, b.tet_source) << what;
}

// Projecting into reused buffers (a stream's pairs, larger and smaller in turn) gives each mesh
// the bits of classify_simplices + decompose_simplices, which lay the output out by per-simplex
// prefix sums (the fused projection lays it out by runs and blocks): several runs of simplices,
// Table 1 and Table 2, with and without values.
TEST(ProjectScratch, ReusedBuffersGiveTheBitsOfClassifyThenDecompose) {
  const SimplexMesh4 large = random_simplices(7, 4000, 300000, true);
  const SimplexMesh4 small = random_simplices(8, 500, 9000, false);
  const SimplexMesh4 empty;
  for (const Decomposition d : {Decomposition::table2, Decomposition::table1}) {
    ProjectOptions o;
    o.decomposition = d;
    const ProjectionFrame frame = make_projection_frame(o.direction);
    ThickTetMesh out;
    ProjectionScratch scratch;
    int call = 0;
    for (const SimplexMesh4* m : {&large, &small, &large, &empty, &small}) {
      ProjectStats reused, fresh;
      project_simplices(*m, o, out, scratch, &reused);
      const ThickTetMesh reference =
          decompose_simplices(*m, frame, classify_simplices(*m, o, &fresh), d);
      const std::string what = std::string(d == Decomposition::table1 ? "table 1" : "table 2") +
                               ", call " + std::to_string(call++);
      expect_same_tets(out, reference, what);
      EXPECT_EQ(reused.simplices, m->simplices.size()) << what;
      EXPECT_EQ(reused.tets, reference.tets.size()) << what;
      EXPECT_EQ(reused.class_count, fresh.class_count) << what;
      EXPECT_EQ(reused.orientation_calls, fresh.orientation_calls) << what;
    }
    EXPECT_GT(large.simplices.size(), 2 * 32 * 4096u);  // more than two runs
  }
}

// Without provenance the tetrahedra are the same; only tet_class and tet_source stay empty.
TEST(ProjectScratch, WithoutProvenanceOnlyTheClassAndSourceArraysAreLeftEmpty) {
  const SimplexMesh4 m = random_simplices(9, 2000, 50000, true);
  const ThickTetMesh full = project_simplices(m, {});
  ProjectOptions o;
  o.tet_provenance = false;
  ThickTetMesh out;
  ProjectionScratch scratch;
  project_simplices(m, {}, out, scratch);  // provenance filled, then left empty on reuse
  project_simplices(m, o, out, scratch);
  EXPECT_TRUE(out.tet_class.empty());
  EXPECT_TRUE(out.tet_source.empty());
  ThickTetMesh expected = full;
  expected.tet_class.clear();
  expected.tet_source.clear();
  expect_same_tets(out, expected, "no provenance");
  EXPECT_GT(out.tets.size(), 0u);
}

}  // namespace
}  // namespace tviv
