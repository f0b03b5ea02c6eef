#pragma once
// Projection of 4-simplices to 3D, exact classification of the five projected points, and the
// decomposition into tetrahedra that carry the thickness dt (the paper's section 4.1, DESIGN.md
// section 3).
//
// Classification. With Q_i = (P_i, 1) for the projected points P_0..P_4, the affine dependence
// sum lambda_i Q_i = 0 has lambda_i = (-1)^i D_i, where D_i = orient3d of the four points other
// than i, in increasing index order (CGAL's sign of det[q-p, r-p, s-p]). The signs of lambda are
// the Radon partition of the five points and decide the class (table below); they come from five
// exact orientation predicates, with no tolerance anywhere.
//
//   positive/negative (zeros aside)   class   tets (Table 2)
//   2/3                               1       6
//   1/4                               2       4
//   2/2, one zero                     3(a)    4
//   1/3, one zero                     3(b)    3
//   1/2, two zeros                    4       2
//   1/1, three zeros                  5       1
//   all zero                          flat    0 (counted, skipped)
//
// Special vertex R (the paper's P5 or P6) = the Radon point, the common point of the hulls of the
// two sides. Its fibre runs between s+ (weighted mean of s over the positive side) and s- (negative
// side), where s is the coordinate along the projection direction. The emitted dt at R is the
// SIGNED fibre length s+ - s- (the one statement of the sign convention; SimplexProjection::dt and
// ThickTetMesh::dt refer here): positive for a positively oriented 4-simplex, negative for an
// inverted one, so that overlapping shadows of a consistently triangulated volume add up to the
// right thickness (DESIGN.md section 1: signed volumes everywhere). The t at R is the mean of the
// time coordinate at the two fibre ends, and so is f at R (the point midway along the fibre: f
// is linear on the 4-simplex, as the extraction interpolates it, and each fibre end's f is its
// side's Radon-weighted mean of the vertex values, as its position is).
//
// Class numbers in files. ProjectionClass's enum values are codes (class 5 is 6). What is
// written for people (tviv project's .vtu/.pvd, the Python module's paper_class) is the paper's
// number, paper_class_number(): 0 flat, 1, 2, 3, 4, 5, with 3(a) and 3(b) both 3 and told apart
// by paper_subclass(): 1 for (a), 2 for (b), 0 for every other class. Histograms (--json
// class_histogram) are keyed by projection_class_name(): "flat", "1", "2", "3a", "3b", "4", "5".
//
// Decomposition (Table 2): the tetrahedra are the cone from R over the boundary triangles of the
// shadow not containing R; combinatorially, every tetrahedron is R plus the five points minus one
// point of each side. Its orientation follows from the five signs (R is a positive combination of
// its side), so every tetrahedron is emitted positively oriented without a new predicate.
// Table 1 (the paper's first attempt, kept as the wrong baseline): the shadow triangulated
// without R, every vertex carrying dt = 1 (a unit weight per tetrahedron, which is what rendering
// Table 1 with a constant density does), so summed dt counts overlapping shadows.
//
// Kernels (template parameter):
//   FilteredExactKernel       exact signs: the double determinant when it clears Shewchuk's
//                             stage-A error bound, else CGAL's Epick orientation (filtered
//                             exact); R and dt in double from the same determinants, with the
//                             exact signs (exact constructions where the doubles underflow).
//                             The default.
//   CgalFilteredKernel        the same with CGAL's Epick orientation on every call (to measure
//                             what the bound in front of it saves).
//   ExactConstructionsKernel  CGAL Epeck: exact signs and exact R, s+, s-, then rounded once. The
//                             reference for the constructed points and dt.
//   NaiveDoubleKernel         double determinants and their floating-point signs. Only the
//                             baseline that shows what goes wrong.
//
// Structural shortcut (projection along +-t only, needs the spatial node count): two vertices
// whose keys name the same spatial node (a grid node at either step, or a point on a time edge)
// project to the same point when their coordinates are bitwise equal (the extraction copies
// coordinates along time edges). That is checked with ==, so the shortcut never relies on an
// arithmetic contract: one coincident pair leaves a single orientation to evaluate (class 5 or
// flat), two pairs or a triple mean at most three distinct points (flat, no predicate). Collinear
// points on one spatial edge are NOT decided from keys: interpolated positions on a slanted edge
// are not collinear in floating point, so the predicates decide them (their filter certifies
// the exact zeros of axis-aligned edges cheaply).
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "tviv/geometry/orientation_predicates.hpp"
#include "tviv/core/meshes.hpp"

namespace tviv {

enum class ProjectionClass : std::uint8_t {
  flat = 0, c1 = 1, c2 = 2, c3a = 3, c3b = 4, c4 = 5, c5 = 6
};
inline constexpr int kProjectionClassCount = 7;

// "flat", "1", "2", "3a", "3b", "4", "5".
std::string_view projection_class_name(ProjectionClass c);
// The paper's class number (0 for flat; 3 for both 3(a) and 3(b)) and the 3(a)/3(b) subclass
// (1 = a, 2 = b, 0 otherwise): see "Class numbers in files" above.
constexpr int paper_class_number(ProjectionClass c) {
  constexpr int number[kProjectionClassCount] = {0, 1, 2, 3, 3, 4, 5};
  return number[static_cast<int>(c)];
}
constexpr int paper_subclass(ProjectionClass c) {
  return c == ProjectionClass::c3a ? 1 : c == ProjectionClass::c3b ? 2 : 0;
}
// Table 2 tetrahedra per class (0, 6, 4, 4, 3, 2, 1).
int table2_tet_count(ProjectionClass c);
// Table 1 tetrahedra per class (0, 2, 1, 2, 1, 1, 1).
int table1_tet_count(ProjectionClass c);
// The class of the sign pattern of lambda (any overall sign).
ProjectionClass projection_class_from_signs(const std::array<std::int8_t, 5>& sign);

struct NaiveDoubleKernel {
  static constexpr std::string_view name = "naive-double";
};
struct FilteredExactKernel {
  static constexpr std::string_view name = "filtered-exact";
};
struct CgalFilteredKernel {  // CGAL's Epick orientation on every call (no filter of ours)
  static constexpr std::string_view name = "cgal-filtered";
};
struct ExactConstructionsKernel {
  static constexpr std::string_view name = "exact-constructions";
};

// A projection direction d (unit) and a fixed orthonormal basis b0, b1, b2 of its complement with
// det[b0 b1 b2 d] = +1, so that signed 4-volumes are the same in the frame as in (x, y, z, t).
// An axis direction gives the other axes (no rounding: projection along t keeps x, y, z bits);
// any other direction a Householder basis.
struct ProjectionFrame {
  std::array<double, 4> direction{0, 0, 0, 1};
  std::array<std::array<double, 4>, 3> basis{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}};
  int axis = 3;         // the axis d lies on (+ or -), or -1
  bool along_t() const { return axis == 3; }
  std::array<double, 3> project(const std::array<double, 4>& p) const;
  double along(const std::array<double, 4>& p) const;  // <p, d>
};

// Normalizes `direction`; throws InputError (parameter "--direction") when it is zero or has a
// NaN or infinite component.
ProjectionFrame make_projection_frame(const std::array<double, 4>& direction);

enum class Decomposition { table2, table1 };

struct ProjectOptions {
  std::array<double, 4> direction{0, 0, 0, 1};
  Decomposition decomposition = Decomposition::table2;
  bool structural_shortcut = true;  // used when along +-t and spatial_node_count > 0
  std::uint64_t spatial_node_count = 0;  // node_count(grid) of the extraction's grid
  bool parallel = true;
  // Fill ThickTetMesh::tet_class and tet_source (the class and the 4-simplex each tetrahedron
  // came from). A caller that only draws the tetrahedra (the renderer reads points, t, dt, f
  // and tets) sets it false: the two arrays are then left empty, and nothing else changes.
  bool tet_provenance = true;
};

// One projected 4-simplex.
struct SimplexProjection {
  ProjectionClass cls = ProjectionClass::flat;
  std::array<std::int8_t, 5> sign{};      // sign of lambda_i
  std::array<double, 3> radon_point{};    // R (unset when flat)
  double t_mid = 0.0;                     // mean t of the two fibre ends at R
  double f_mid = 0.0;                     // mean f of the two fibre ends at R (NaN without values)
  double dt = 0.0;                        // signed fibre length at R
  bool from_shortcut = false;             // decided by the structural shortcut
};

struct ProjectStats {
  std::uint64_t simplices = 0;
  std::uint64_t tets = 0;
  std::array<std::uint64_t, kProjectionClassCount> class_count{};
  std::uint64_t shortcut_decided = 0;   // simplices classified by the structural shortcut
  std::uint64_t shortcut_rejected = 0;  // keys named one node but coordinates differed
  std::uint64_t orientation_calls = 0;  // orientation predicates evaluated
  // The filtered kernel's full classifications: predicate calls and filter failures (decided by
  // CGAL). Counted only when built with TVIV_PREDICATE_STATS; zero otherwise.
  PredicateStats predicates;
  double classify_seconds = 0.0;
  double emit_seconds = 0.0;
  double tets_per_simplex() const {
    return simplices ? static_cast<double>(tets) / static_cast<double>(simplices) : 0.0;
  }
};

// Projects and classifies one 4-simplex given by its five 4D points (no shortcut; f_mid is NaN:
// no values given).
template <class Kernel = FilteredExactKernel>
SimplexProjection project_simplex(const std::array<std::array<double, 4>, 5>& p,
                                  const ProjectionFrame& frame);

// Every simplex of `mesh`, in order. Throws InputError on NaN/infinite coordinates or indices
// out of range.
template <class Kernel = FilteredExactKernel>
std::vector<SimplexProjection> classify_simplices(const SimplexMesh4& mesh,
                                                  const ProjectOptions& options,
                                                  ProjectStats* stats = nullptr);

// The tetrahedra of already classified simplices. Points: first the projected input points (own
// t and f, dt = 0; dt = 1 for Table 1), then one R per non-flat simplex (Table 2 only), in simplex
// order. f is filled when mesh.values has one value per point, else left empty.
// Tets are emitted in simplex order, each positively oriented (see above).
ThickTetMesh decompose_simplices(const SimplexMesh4& mesh, const ProjectionFrame& frame,
                                 const std::vector<SimplexProjection>& projection,
                                 Decomposition decomposition, bool parallel = true);

// classify_simplices + decompose_simplices.
template <class Kernel = FilteredExactKernel>
ThickTetMesh project_simplices(const SimplexMesh4& mesh, const ProjectOptions& options = {},
                               ProjectStats* stats = nullptr);

// What a projection works in besides its output: the classification of a run of simplices at a
// time (a fixed number, whatever the mesh's size) and each point's spatial node. Kept by a
// caller that projects many meshes in turn (a stream of step pairs) and handed to every call.
struct ProjectionScratch {
  std::vector<SimplexProjection> classes;
  std::vector<std::uint64_t> spatial_node;
  struct Block {  // one block of simplices of a run: its counts, summed in block order
    std::array<std::uint64_t, kProjectionClassCount> class_count{};
    std::uint64_t decided = 0, rejected = 0, orientation_calls = 0;
    PredicateStats predicates;
    std::uint64_t tet_offset = 0, r_offset = 0;  // where its tetrahedra and R points start
  };
  std::vector<Block> blocks;
};

// project_simplices into `out`, which is overwritten: the same bits as the one above, but its
// arrays and the scratch keep their capacity from call to call, so a stream that projects every
// pair into the same `out` does not map, fault in and value-initialise fresh arrays per pair
// (classes are made and drawn on in runs of simplices, then the next run reuses them). Each
// array of `out` is resized to this mesh's count and every element written.
template <class Kernel = FilteredExactKernel>
void project_simplices(const SimplexMesh4& mesh, const ProjectOptions& options, ThickTetMesh& out,
                       ProjectionScratch& scratch, ProjectStats* stats = nullptr);

// Compares two classifications simplex by simplex: the number of simplices whose class or sign
// pattern differ.
std::uint64_t count_classification_differences(const std::vector<SimplexProjection>& a,
                                               const std::vector<SimplexProjection>& b);

}  // namespace tviv
