// The mutation catalog (validate/mutations.hpp): the whole matrix "mutation x validator" against
// the expected one below, written from what each validator reads and what each defect changes
// (not copied from a run), so that a validator that goes blind fails here; plus every mutation
// caught by at least one validator and every validator catching at least one mutation.
//
// The expected matrix is the one the validators SHOULD give once the blind spots of issue 13
// are closed; entries marked with a blind-spot number fail until that fix is in:
//   1  boundary_pieces vertex_mask takes a node at alpha for an alpha vertex
//   2  the simplex-volume check cannot see where R is (closed by the thick-vertex check)
//   3  the orientation check counts inverted simplices but never fails on them
//   5  the slice check compares total volume only, not the tetrahedra by vertex identity
//   8  constant thickness meets only the all-inside entry (closed by linear-thickness)
// A new validator is a new column: each needs its entries here.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include "test_support.hpp"
#include "tviv/validate/mutations.hpp"

namespace tviv {
namespace {

enum Expect { caught, missed };

struct Expected {
  const char* mutation;
  const char* validator;
  Expect expect;
  int blind_spot;  // issue 13 item that must be fixed for this entry to hold (0: holds today)
  const char* reason;
};

// Cells not listed below, for a validator that applies to the mutation's input: missed, for
// the validator's reason here (what it reads, which those mutations leave consistent).
const std::map<std::string, std::string> kMissedBecause = {
    {"table.entries", "the entry stays a valid pseudo-manifold with its boundary on facets and isosurfaces"},
    {"table.volumes", "the entry's signed volume still equals its region's"},
    {"table.facets", "neighbouring entries still triangulate shared facets alike"},
    {"table.quality", "report only: it fails above a maximum fraction of inverted simplices, none is set"},
    {"table.compare", "measure and boundary vector areas unchanged"},
    {"volume.facets", "combinatorial: every face stays paired oppositely or on a boundary"},
    {"volume.orientations", "no simplex changes sign at the table's positions"},
    {"volume.total", "the total signed 4-volume is unchanged"},
    {"volume.slice@t1", "the volume at t1 is untouched"},
    {"volume.slice@t2", "the volume at t2 is untouched"},
    {"volume.tetgen", "no two surface triangles are made to cross (holes and mislabels are not intersections)"},
    {"volume.surfaces", "the alpha and beta surfaces still bound the slices at t1 and t2"},
    {"projection.finite", "every number stays finite and every index in range"},
    {"projection.simplex-volume", "per simplex, sum of volume x mean dt still equals the 4-volume"},
    {"projection.fibre", "summed dt still equals the clipped fibre"},
    {"projection.constant-thickness",
     "the defect is not in a fully inside cell, the only cells it samples (issue 13 item 8)"},
    {"projection.point-times", "the projected input points keep their t"},
    {"projection.thick-vertex", "every simplex keeps one thick vertex, carrying the simplex's fibre through it"},
    {"projection.linear-thickness", "the summed dt in every cell still equals the linear field's closed-form fibre"},
    {"image.vs-reference", "the image is what PT gives for the tetrahedra"},
    {"image.re-render", "the image is bit-identical to a re-render"},
};

// clang-format off
const Expected kExpected[] = {
    // --- table entries (the tetrahedron's interval table) ---
    {"table.simplex-dropped", "table.entries", caught, 0, "faces it shared become boundary faces inside the cell"},
    {"table.simplex-dropped", "table.volumes", caught, 0, "the entry is short by a non-vertical simplex's volume"},
    {"table.simplex-dropped", "table.facets", caught, 0, "it had a face on the cell boundary: that facet's triangulation loses a triangle"},
    {"table.simplex-dropped", "table.compare", caught, 0, "measure differs from the reference entry"},
    {"table.codes-swapped", "table.entries", caught, 0, "negative determinant at midpoints; shared faces with equal orientation"},
    {"table.codes-swapped", "table.volumes", caught, 0, "signed sum changes by twice a non-zero determinant"},
    {"table.codes-swapped", "table.facets", caught, 0, "its face on the cell boundary is reversed: not opposite to the neighbour's"},
    {"table.codes-swapped", "table.compare", caught, 0, "signed volume differs"},
    {"table.simplex-duplicated", "table.entries", caught, 0, "a repeated simplex"},
    {"table.simplex-duplicated", "table.volumes", caught, 0, "sum too large by a non-zero determinant"},
    {"table.simplex-duplicated", "table.facets", caught, 0, "its boundary-facet triangle is listed twice"},
    {"table.simplex-duplicated", "table.compare", caught, 0, "measure differs"},
    {"table.vertex-code-changed", "table.entries", caught, 0, "the changed simplex no longer fits its neighbours"},
    {"table.vertex-code-changed", "table.volumes", caught, 0, "the simplex's determinant changes, the region does not"},
    {"table.vertex-code-changed", "table.facets", caught, 0, "the simplex touched the cell boundary: that facet's triangulation changes"},
    {"table.vertex-code-changed", "table.compare", caught, 0, "measure and iso-vertex set differ"},
    {"table.mirrored-triangulation", "table.facets", caught, 0, "the one check that compares triangulations across cells"},
    {"table.mirrored-triangulation", "table.entries", missed, 0, "a mirror image of a valid entry is valid"},
    {"table.mirrored-triangulation", "table.compare", missed, 0, "same region, same boundary vector areas: compare is triangulation-blind by design"},
    {"table.mirrored-case-entry", "table.entries", caught, 0, "iso-vertices on edges that are not bipolar under these labels"},
    {"table.mirrored-case-entry", "table.facets", caught, 0, "the mirror region's facets do not match the neighbours'"},
    {"table.mirrored-case-entry", "table.compare", caught, 0, "boundary vector areas and iso-vertex sets differ"},
    {"table.mirrored-case-entry", "table.volumes", missed, 0, "a reflection keeps volume: the mirror region has the right one"},
    // --- the 4D volume (linear field, 6^3 grid, two steps) ---
    {"volume.simplex-dropped", "volume.facets", caught, 0, "its five faces lose their partner: cracks"},
    {"volume.simplex-dropped", "volume.total", caught, 0, "the volume is short by the simplex's"},
    {"volume.simplex-duplicated", "volume.facets", caught, 0, "its faces are used three times"},
    {"volume.simplex-duplicated", "volume.total", caught, 0, "the simplex's volume counts twice"},
    {"volume.simplex-flipped", "volume.facets", caught, 0, "its faces have the same orientation as their partners'"},
    {"volume.simplex-flipped", "volume.orientations", caught, 3, "negative at the table's positions: a wrong orientation, not interpolation"},
    {"volume.simplex-flipped", "volume.total", caught, 0, "the total changes by twice the simplex's volume"},
    {"volume.all-flipped", "volume.facets", missed, 0, "every pair still opposite, every boundary face still on its boundary"},
    {"volume.all-flipped", "volume.orientations", caught, 3, "every simplex negative at the table's positions"},
    {"volume.all-flipped", "volume.total", caught, 0, "the total is negated"},
    {"volume.all-flipped", "volume.slice@t1", caught, 0, "slice tetrahedra come out negative: negative volume"},
    {"volume.all-flipped", "volume.slice@t2", caught, 0, "slice tetrahedra come out negative: negative volume"},
    {"volume.vertex-off-edge", "volume.total", caught, 0, "an alpha-boundary point moved: the boundary and the volume move"},
    {"volume.vertex-key-changed", "volume.slice@t1", caught, 5, "the slice's tetrahedra no longer have the 3D table's vertex keys at t1"},
    {"volume.vertex-key-changed", "volume.facets", missed, 0, "an interior node at the same step: the same boundary bits"},
    {"volume.vertex-key-changed", "volume.orientations", caught, 3, "the new key names a node off the simplex's cell (a table entry uses only its own cell's nodes and edges)"},
    {"volume.simplex-from-another-cell", "volume.facets", caught, 0, "its own place is a crack, the copy's faces are used three times"},
    {"volume.simplex-from-another-cell", "volume.orientations", caught, 3, "its vertices are not on the cell it is listed under"},
    {"volume.simplex-from-another-cell", "volume.total", caught, 0, "the two cells' crossings sit at different places: the copy's volume differs"},
    {"volume.cell-retriangulated", "volume.facets", caught, 0, "the cell's outer faces no longer match its neighbours'"},
    {"volume.cell-retriangulated", "volume.total", missed, 0, "the same region triangulated otherwise"},
    {"volume.cell-retriangulated", "volume.slice@t1", missed, 0, "the faces that differ are the cell's spatial ones; its face in t1 is triangulated as before (same slice tetrahedra)"},
    {"volume.cell-retriangulated", "volume.slice@t2", missed, 0, "likewise its face in t2"},
    {"volume.zero-volume-simplex-added", "volume.orientations", caught, 3, "crossings of other cells listed under cell 0 (five alpha crossings of a linear field are coplanar, an excuse only within one cell)"},
    {"volume.zero-volume-simplex-added", "volume.facets", missed, 0, "its faces lie in t = t1: time-boundary faces used once"},
    {"volume.zero-volume-simplex-added", "volume.total", missed, 0, "it adds zero"},
    {"volume.plateau-simplex-dropped", "volume.facets", caught, 1, "its faces of nodes at alpha are no alpha boundary: cracks"},
    {"volume.plateau-simplex-dropped", "volume.total", caught, 0, "the volume is short by the simplex's"},
    // --- slices ---
    {"slice.time-face-simplex-dropped", "volume.facets", caught, 0, "its four faces off t1 lose their partner: cracks"},
    {"slice.time-face-simplex-dropped", "volume.total", caught, 0, "the volume is short by the simplex's"},
    {"slice.time-face-simplex-dropped", "volume.slice@t1", caught, 0, "the slice at t1 lacks the simplex's face, a tetrahedron of the 3D table's"},
    {"slice.time-face-simplex-dropped", "volume.surfaces", caught, 0, "the hole's triangles bound the t1 slice but lie on no surface"},
    {"slice.vertex-moved-along-edge", "volume.total", caught, 0, "an alpha-boundary point moved along its edge: the volume changes"},
    {"slice.vertex-moved-along-edge", "volume.slice@t2", caught, 0, "the slice's volume differs from the 3D table's at t2"},
    // --- boundary pieces ---
    {"boundary.alpha-vertex-slid", "volume.tetgen", caught, 0, "the alpha surface at t1 folds over its neighbours: triangles cross"},
    {"boundary.alpha-vertex-slid", "volume.total", missed, 0, "moving a vertex within a flat boundary keeps the signed volume"},
    {"boundary.alpha-vertex-slid", "volume.slice@t1", caught, 5, "same tetrahedra by vertex identity, but the slice check also compares every shared vertex's position bit for bit with the 3D table's"},
    {"boundary.alpha-facet-dropped", "volume.surfaces", caught, 0, "a boundary triangle of the t1 slice is on no surface"},
    {"boundary.facet-alpha-to-beta", "volume.surfaces", caught, 0, "a beta triangle whose values are alpha"},
    {"boundary.grid-face-on-alpha", "volume.surfaces", caught, 0, "an alpha triangle whose values are not alpha"},
    {"boundary.vertex-level-flipped", "volume.facets", caught, 0, "alpha faces holding a beta-labelled vertex lie on no boundary: cracks"},
    {"boundary.vertex-level-flipped", "volume.surfaces", caught, 0, "the triangles around it bound the slice but are on neither surface"},
    {"boundary.vertex-level-flipped", "volume.slice@t1", caught, 5, "its key no longer names the 3D table's alpha crossing"},
    // --- the projection (a 3^3 block of the linear volume, along t) ---
    {"projection.radon-moved", "projection.fibre", caught, 0, "dt interpolated from a wrong apex differs from the clipped fibre"},
    {"projection.radon-moved", "projection.simplex-volume", missed, 0, "cones over the shadow's closed boundary: their volumes sum to the shadow's wherever R is (item 2)"},
    {"projection.dt-sign-flipped", "projection.simplex-volume", caught, 0, "the simplex's integral changes sign"},
    {"projection.dt-sign-flipped", "projection.fibre", caught, 0, "summed dt wrong over the simplex's shadow"},
    {"projection.dt-sign-flipped", "projection.constant-thickness", caught, 0, "in a fully inside cell: summed dt is no longer t2 - t1"},
    {"projection.dt-scaled", "projection.simplex-volume", caught, 0, "a relative error of 1e-3, far above the rounding bound"},
    {"projection.dt-scaled", "projection.fibre", caught, 0, "summed dt off by 1e-3 relative over the shadow"},
    {"projection.tet-dropped", "projection.simplex-volume", caught, 0, "the simplex's integral is short by the tetrahedron's"},
    {"projection.tet-dropped", "projection.fibre", caught, 0, "summed dt short where the tetrahedron was"},
    {"projection.tet-dropped", "projection.constant-thickness", caught, 0, "in a fully inside cell: a hole in the constant thickness"},
    {"projection.tet-duplicated", "projection.simplex-volume", caught, 0, "the tetrahedron's integral counts twice"},
    {"projection.tet-duplicated", "projection.fibre", caught, 0, "summed dt too large over the tetrahedron"},
    {"projection.class-swapped", "projection.simplex-volume", caught, 0, "class 2's cones cover only part of a class 1 shadow"},
    {"projection.class-swapped", "projection.fibre", caught, 0, "summed dt wrong over the uncovered part"},
    {"projection.class-swapped", "projection.constant-thickness", caught, 0, "in a fully inside cell: thickness below t2 - t1"},
    {"projection.table1", "projection.simplex-volume", caught, 0, "dt = 1 everywhere: the sum is the shadow's volume, not the 4-volume"},
    {"projection.table1", "projection.fibre", caught, 0, "summed dt counts overlapping shadows"},
    {"projection.table1", "projection.constant-thickness", caught, 0, "the paper's Figure 4: Table 1 fails the constant plate"},
    {"projection.t-changed", "projection.point-times", caught, 0, "a projected point whose t is not its 4D point's"},
    {"projection.t-changed", "projection.simplex-volume", missed, 0, "reads dt, not t"},
    {"projection.t-changed", "projection.fibre", missed, 0, "reads dt, not t"},
    {"projection.t-changed", "projection.constant-thickness", missed, 0, "reads dt, not t"},
    {"projection.dt-nan", "projection.finite", caught, 0, "a NaN dt"},
    {"projection.dt-nan", "projection.simplex-volume", caught, 0, "a NaN error counts as a failure"},
    {"projection.dt-nan", "projection.fibre", caught, 0, "summed dt is NaN over the shadow"},
    // The thick-vertex check reads each simplex's R: its dt against the fibre through it.
    {"projection.radon-moved", "projection.thick-vertex", caught, 2, "the fibre through the moved R is not the dt R carries"},
    {"projection.dt-sign-flipped", "projection.thick-vertex", caught, 2, "dt at R is compared with the signed fibre"},
    {"projection.dt-scaled", "projection.thick-vertex", caught, 2, "dt at R off by 1e-3 relative, far above the bound"},
    {"projection.table1", "projection.thick-vertex", caught, 2, "Table 1 has no thick vertex: its silhouette vertices carry dt = 1"},
    {"projection.dt-nan", "projection.thick-vertex", caught, 2, "R carries a non-finite dt"},
    {"projection.class-swapped", "projection.thick-vertex", caught, 0, "the tets' class is not the one the exact signs of lambda give"},
    // The linear-thickness check samples every one of the block's 27 cells 16 times against the
    // linear field's closed-form fibre, so a defect of dt or of the tetrahedra in any cell shows.
    {"projection.radon-moved", "projection.linear-thickness", caught, 8, "dt interpolated from a wrong apex over a crossed cell"},
    {"projection.dt-sign-flipped", "projection.linear-thickness", caught, 8, "summed dt wrong over the simplex's shadow"},
    {"projection.dt-scaled", "projection.linear-thickness", caught, 8, "summed dt off by 1e-3 relative, far above rounding"},
    {"projection.tet-dropped", "projection.linear-thickness", caught, 8, "summed dt short where the tetrahedron was"},
    {"projection.tet-duplicated", "projection.linear-thickness", caught, 8, "summed dt too large over the tetrahedron"},
    {"projection.class-swapped", "projection.linear-thickness", caught, 8, "summed dt wrong over the uncovered part"},
    {"projection.table1", "projection.linear-thickness", caught, 8, "summed dt counts overlapping shadows"},
    {"projection.dt-nan", "projection.linear-thickness", caught, 8, "summed dt is NaN in the cell (a NaN error fails)"},
    // --- rendered images (64 x 64, exact variant) ---
    {"image.tet-missing", "image.vs-reference", caught, 0, "a thick tetrahedron's optical depth is missing: far above 1e-3"},
    {"image.tet-missing", "image.re-render", caught, 0, "differs from the full render"},
    {"image.opacity-scaled", "image.vs-reference", caught, 0, "5 % more extinction: far above 1e-3 in display values"},
    {"image.opacity-scaled", "image.re-render", caught, 0, "differs from the render at the right extinction"},
    {"image.pixel-nudged", "image.re-render", caught, 0, "not bit-identical"},
    {"image.pixel-nudged", "image.vs-reference", missed, 0, "1e-4 is below the 1e-3 by which PT may legitimately differ from the reference"},
};
// clang-format on

const MutationMatrix& matrix() {
  static const MutationMatrix m = run_mutation_matrix();
  return m;
}

TEST(MutationCatalog, HasAtLeast25NamedMutationsOverEveryStage) {
  std::set<std::string> names;
  std::set<MutationStage> stages;
  for (const Mutation& m : mutation_catalog()) {
    EXPECT_TRUE(names.insert(m.name).second) << "duplicate name " << m.name;
    EXPECT_FALSE(m.description.empty()) << m.name;
    stages.insert(m.stage);
  }
  EXPECT_GE(names.size(), 25u);
  EXPECT_EQ(stages.size(), 6u) << "table, volume, slice, boundary, projection, image";
}

TEST(MutationCatalog, EveryValidatorPassesTheCorrectInputs) {
  EXPECT_TRUE(matrix().baseline_failures.empty())
      << ::testing::PrintToString(matrix().baseline_failures);
}

TEST(MutationCatalog, MatrixIsTheExpectedOne) {
  const MutationMatrix& m = matrix();
  std::map<std::pair<std::string, std::string>, const Expected*> table;
  for (const Expected& e : kExpected) {
    EXPECT_TRUE(table.emplace(std::pair{std::string(e.mutation), std::string(e.validator)}, &e).second)
        << "listed twice: " << e.mutation << " x " << e.validator;
    EXPECT_NE(std::find(m.mutations.begin(), m.mutations.end(), e.mutation), m.mutations.end())
        << "no mutation " << e.mutation;
    EXPECT_NE(std::find(m.validators.begin(), m.validators.end(), e.validator), m.validators.end())
        << "no validator " << e.validator;
  }
  for (std::size_t v = 0; v < m.validators.size(); ++v)
    EXPECT_TRUE(kMissedBecause.count(m.validators[v]))
        << "new validator " << m.validators[v] << ": add its expected entries and a reason";
  for (std::size_t r = 0; r < m.mutations.size(); ++r)
    for (std::size_t v = 0; v < m.validators.size(); ++v) {
      const MutationCell got = m.cells[r][v];
      const auto it = table.find({m.mutations[r], m.validators[v]});
      if (got == MutationCell::not_applicable) {
        EXPECT_EQ(it, table.end()) << m.mutations[r] << " x " << m.validators[v]
                                   << ": expected to apply, but the validator did not run";
        continue;
      }
      const bool want = it != table.end() && it->second->expect == caught;
      const std::string why = it != table.end() ? it->second->reason : kMissedBecause.count(m.validators[v]) ? kMissedBecause.at(m.validators[v]) : "?";
      const int blind = it != table.end() ? it->second->blind_spot : 0;
      EXPECT_EQ(got == MutationCell::caught, want)
          << m.mutations[r] << " x " << m.validators[v] << ": expected "
          << (want ? "caught" : "missed") << " (" << why << ")"
          << (blind ? ", holds once issue 13 item " + std::to_string(blind) + " is fixed" : "")
          << "; got " << to_string(got) << (m.details[r][v].empty() ? "" : ": " + m.details[r][v]);
    }
}

TEST(MutationCatalog, EveryMutationIsCaughtAndEveryValidatorCatches) {
  EXPECT_TRUE(matrix().uncaught_mutations().empty()) << ::testing::PrintToString(matrix().uncaught_mutations());
  EXPECT_TRUE(matrix().blind_validators().empty()) << ::testing::PrintToString(matrix().blind_validators());
  for (const MutationValidator& v : mutation_validators())
    if (!v.silent_reason.empty()) {
      const auto i = std::find(matrix().validators.begin(), matrix().validators.end(), v.name);
      EXPECT_EQ(matrix().catches(static_cast<std::size_t>(i - matrix().validators.begin())), 0u)
          << v.name << " catches a mutation: its silent_reason is stale";
    }
  EXPECT_TRUE(matrix().passed());
}

TEST(MutationCatalog, MutationsAreDeterministicAndSmall) {
  const auto fx = make_mutation_fixtures();
  for (const char* name : {"volume.simplex-dropped", "projection.radon-moved", "table.codes-swapped"}) {
    const Mutation* m = find_mutation(name);
    ASSERT_NE(m, nullptr) << name;
    const MutationSubject good = correct_subject(fx, m->input, m->volume);
    const MutationSubject a = m->apply(good, 7), b = m->apply(good, 7);
    EXPECT_EQ(a.mesh.simplices, b.mesh.simplices) << name;
    EXPECT_EQ(a.tets.points, b.tets.points) << name;
    EXPECT_TRUE(a.table.entries == b.table.entries) << name;
  }
  // One defect each: one simplex fewer, one point moved, one entry changed.
  const MutationSubject v = correct_subject(fx, MutationInput::volume);
  EXPECT_EQ(find_mutation("volume.simplex-dropped")->apply(v, 1).mesh.simplices.size(), v.mesh.simplices.size() - 1);
  const MutationSubject p = correct_subject(fx, MutationInput::projection);
  const MutationSubject moved = find_mutation("projection.radon-moved")->apply(p, 1);
  std::size_t changed = 0;
  for (std::size_t i = 0; i < p.tets.points.size(); ++i) changed += moved.tets.points[i] != p.tets.points[i];
  EXPECT_EQ(changed, 1u);
  const MutationSubject t = correct_subject(fx, MutationInput::table);
  const MutationSubject swapped = find_mutation("table.codes-swapped")->apply(t, 1);
  std::size_t entries = 0;
  for (std::size_t c = 0; c < t.table.entries.size(); ++c) entries += !(swapped.table.entries[c] == t.table.entries[c]);
  EXPECT_EQ(entries, 1u);
}

TEST(MutationCatalog, CommandLineOptions) {
  // --mutations reads no data: the extraction options are neither required nor accepted.
  const auto both = test::run_tviv("validate --mutations --alpha 1");
  EXPECT_EQ(both.exit_code, 2) << both.err;
  const auto none = test::run_tviv("validate --beta 2 --data synthetic:ramp");
  EXPECT_EQ(none.exit_code, 2) << none.err;
  EXPECT_NE(none.err.find("--alpha: missing"), std::string::npos) << none.err;
  const auto interval = test::run_tviv("validate --mutations --interval 1,2");
  EXPECT_EQ(interval.exit_code, 2) << interval.err;
}

}  // namespace
}  // namespace tviv
