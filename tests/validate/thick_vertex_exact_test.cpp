// check_thick_vertices in projection classes 3(a), 3(b), 4 and 5, where R lies on the shadow's
// boundary and is judged against the exact Radon point and fibre length (thickness_validators.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tviv/validate/stress.hpp"
#include "tviv/validate/thickness.hpp"

namespace tviv {
namespace {

StressCase family(const std::string& name) {
  for (auto& c : make_stress_cases(1, 1))
    if (c.family == name) return c;
  ADD_FAILURE() << "no stress family " << name;
  return {};
}

// The thick vertex of simplex s (the one point after the projected input points).
std::uint32_t thick_vertex(const SimplexMesh4& mesh, const ThickTetMesh& t, std::uint32_t s) {
  for (std::size_t k = 0; k < t.tets.size(); ++k)
    if (t.tet_source[k] == s)
      for (auto v : t.tets[k])
        if (v >= mesh.points.size()) return v;
  ADD_FAILURE() << "simplex " << s << " has no thick vertex";
  return 0;
}

ProjectionClass class_of(const ThickTetMesh& t, std::uint32_t s) {
  for (std::size_t k = 0; k < t.tets.size(); ++k)
    if (t.tet_source[k] == s) return static_cast<ProjectionClass>(t.tet_class[k]);
  return ProjectionClass::flat;
}

// The "classes" family: one simplex per class of the paper's Figure 2, in the order 1, 2, 3(a),
// 3(b), 4, 5, flat, with R and |dt| worked out by hand from its coordinates (stress_families.cpp):
//   3(a): the diagonals of the square (0,0)-(2,2) at t = 0 and (2,0)-(0,2) at t = 1 cross at
//         (1, 1, 0): |dt| = 1;
//   3(b): (1, 1, 0) at t = 3 over the triangle (0,0), (3,0), (0,3) at t = 0: |dt| = 3;
//   4:    (1, 0, 0) at t = 0.5 on the segment (0,0,0) t = 0 to (2,0,0) t = 2 (t = 1 there):
//         |dt| = 0.5;
//   5:    the origin at t = 0 and t = 1: |dt| = 1.
struct HandCase {
  std::uint32_t simplex;
  ProjectionClass cls;
  std::array<double, 3> r;
  double abs_dt;
};
constexpr HandCase kHand[] = {{2, ProjectionClass::c3a, {1, 1, 0}, 1.0},
                              {3, ProjectionClass::c3b, {1, 1, 0}, 3.0},
                              {4, ProjectionClass::c4, {1, 0, 0}, 0.5},
                              {5, ProjectionClass::c5, {0, 0, 0}, 1.0}};

TEST(ThickVertexExact, ChecksEveryClassOfTheFigure2SimplicesWithoutSkipping) {
  const StressCase c = family("classes");
  const ProjectionFrame f = make_projection_frame(c.options.direction);
  const ThickTetMesh t = project_simplices(c.mesh, c.options);
  for (const HandCase& h : kHand) {
    ASSERT_EQ(class_of(t, h.simplex), h.cls) << "simplex " << h.simplex;
    const std::uint32_t r = thick_vertex(c.mesh, t, h.simplex);
    EXPECT_EQ(t.points[r], h.r) << "simplex " << h.simplex;  // exact in double (see above)
    EXPECT_EQ(std::abs(t.dt[r]), h.abs_dt) << "simplex " << h.simplex;
  }
  const auto tv = check_thick_vertices(c.mesh, t, f);
  EXPECT_TRUE(tv.passed) << tv.worst;
  EXPECT_EQ(tv.checked, 6u);  // every simplex with tets (the flat one has none)
  EXPECT_EQ(tv.skipped_items, 0u);
}

// Moving R a little in a class 3-5 simplex (along the shadow's boundary or off it) or changing
// its dt by a relative 1e-9: the integrals cannot see the first (the cone over the boundary has
// the shadow's volume wherever its apex is), this check must see both.
TEST(ThickVertexExact, MovedRAndWrongDtInClasses3To5Fail) {
  const StressCase c = family("classes");
  const ProjectionFrame f = make_projection_frame(c.options.direction);
  const ThickTetMesh good = project_simplices(c.mesh, c.options);
  for (const HandCase& h : kHand) {
    const std::uint32_t r = thick_vertex(c.mesh, good, h.simplex);
    for (int axis = 0; axis < 3; ++axis) {
      ThickTetMesh moved = good;
      moved.points[r][static_cast<std::size_t>(axis)] += 1e-9;  // far above rounding at scale 1
      const auto tv = check_thick_vertices(c.mesh, moved, f);
      EXPECT_FALSE(tv.passed) << projection_class_name(h.cls) << " axis " << axis;
      EXPECT_EQ(tv.failures, 1u) << projection_class_name(h.cls);
      EXPECT_EQ(tv.worst_index, static_cast<std::int64_t>(h.simplex)) << tv.worst;
    }
    ThickTetMesh wrong_dt = good;
    wrong_dt.dt[r] *= 1 + 1e-9;
    const auto tv = check_thick_vertices(c.mesh, wrong_dt, f);
    EXPECT_FALSE(tv.passed) << projection_class_name(h.cls);
    EXPECT_EQ(tv.worst_index, static_cast<std::int64_t>(h.simplex)) << tv.worst;
  }
}

// A rotated frame (the projected points are rounded): every class 3(a), 4 and 5 simplex of the
// plate seen along (1, 1, 0, 0) passes, and each fails once its R is moved by 1e-9 of the
// plate's size, or its tets claim another class.
TEST(ThickVertexExact, RotatedPlateClasses3To5PassAndFailWhenMoved) {
  const StressCase c = family("plate-along-xy");
  const ProjectionFrame f = make_projection_frame(c.options.direction);
  const ThickTetMesh good = project_simplices(c.mesh, c.options);
  const auto ok = check_thick_vertices(c.mesh, good, f);
  EXPECT_TRUE(ok.passed) << ok.worst;
  EXPECT_EQ(ok.skipped_items, 0u);
  int moved_cases = 0;
  for (std::uint32_t s = 0; s < c.mesh.simplices.size(); s += 7) {
    const ProjectionClass cls = class_of(good, s);
    if (cls == ProjectionClass::c1 || cls == ProjectionClass::c2 || cls == ProjectionClass::flat)
      continue;
    ThickTetMesh moved = good;
    moved.points[thick_vertex(c.mesh, good, s)][2] += 1e-9;
    const auto tv = check_thick_vertices(c.mesh, moved, f);
    EXPECT_FALSE(tv.passed) << "simplex " << s << " class " << projection_class_name(cls);
    EXPECT_EQ(tv.worst_index, static_cast<std::int64_t>(s)) << tv.worst;
    ++moved_cases;
  }
  EXPECT_GT(moved_cases, 10);
  ThickTetMesh relabelled = good;
  for (std::size_t k = 0; k < relabelled.tets.size(); ++k)
    if (relabelled.tet_source[k] == 0)
      relabelled.tet_class[k] = static_cast<std::uint8_t>(
          class_of(good, 0) == ProjectionClass::c5 ? ProjectionClass::c4 : ProjectionClass::c5);
  const auto tv = check_thick_vertices(c.mesh, relabelled, f);
  EXPECT_FALSE(tv.passed);
  EXPECT_EQ(tv.worst_index, 0) << tv.worst;
}

}  // namespace
}  // namespace tviv
