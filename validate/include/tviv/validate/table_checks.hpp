#pragma once
// Validators for lookup tables (table_generation.hpp conventions). Each returns a report with
// pass/fail, counts and the worst offender; none trusts the generator's own code path:
// determinants are recomputed here in exact integer arithmetic at midpoint positions, and the
// independent volume uses CGAL's dD Delaunay triangulation (not the placing triangulation the
// tables are built with).
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "tviv/geometry/interval_table.hpp"
#include "tviv/geometry/table_generation.hpp"
#include "tviv/validate/check_report.hpp"

namespace tviv::validate {

// Orientation: every check reads a table in tviv's positive convention. A table that declares
// the negative orientation (LookupTable::orientation, from a file's isoPolyOrientation, as IJK's
// tables do) is checked with every simplex reversed, and the report's detail says so; an
// unoriented (NoOrient) one is checked as positive, saying so.
//
// A table check's report (check_report.hpp): checked counts entries (or entry pairs, or
// simplices); worst_index is the case code of the worst offender (worst_kind "case"; the
// smallest code on ties), worst what is wrong with it; fraction is set by the quality check.
using TableCheckReport = ::tviv::CheckReport;

// Entry structure, for every entry of `table`:
//   codes valid (in range, no repeats inside a simplex, no repeated simplex);
//   pseudo-manifold: every face of codimension 1 is shared by at most two simplices, and when
//     by two, with opposite induced orientations;
//   boundary faces (shared by one simplex) lie on one facet of the polytope, or (interval
//     tables) all on the alpha isosurface (codes 2e) or all on the beta one (codes 2e + 1);
//   no zero-volume simplex: interval simplices have a positive determinant at midpoint
//     positions, or a zero one while being non-degenerate lifted into P x [0, 1] (a vertical
//     simplex, counted in counts["vertical"]); isosurface simplices span a (D-1)-flat, with
//     every positive vertex on their non-negative side (orientation rule).
// counts: simplices, boundary_faces, interior_faces, bad_code, non_manifold, bad_orientation,
//   stray_boundary, degenerate, inverted, vertical.
TableCheckReport check_entries(const LookupTable& table);

// Interval tables: per entry, the sum of the simplices' determinants at midpoint positions equals
// D! (vol(R_alpha) - vol(R_beta)) exactly, R_L being the hull of the vertices at or above L and
// the midpoints of the edges crossing L (volumes from CGAL's dD Delaunay triangulation).
// counts: volume_mismatch.
TableCheckReport check_volumes(const LookupTable& table);

// Entry source for the validators that look entries up by case code.
using EntrySource = std::function<std::shared_ptr<const TableEntry>(std::uint64_t)>;

// Facet consistency: for every way two cells of this polytope meet across a facet (cubes:
// opposite sides of an axis, translated; simplices and prisms: any facet pair, vertices matched
// in increasing order, as a common global vertex order gives), entries whose labels agree on the
// facet must induce the same triangulation of it, with opposite orientations once both cells
// are placed in one frame (when the gluing map reverses orientation, e.g. a tetrahedron glued to
// a mirror copy, the extraction flips that cell's simplices, so the local faces must be equal).
// Exhaustive over every entry of a complete table; with random_pairs > 0 instead, that many
// random adjacent pairs (for the lazy 4-cube interval table), drawn from `seed`.
// counts: pairings, facet_classes, mismatched_triangulation, mismatched_orientation.
TableCheckReport check_facet_consistency(const Polytope& polytope, TableType type,
                                         const EntrySource& entries,
                                         std::uint64_t random_pairs = 0, std::uint64_t seed = 1);
TableCheckReport check_facet_consistency(const LookupTable& complete_table);

// Interpolated quality (interval tables): `samples` sets of random values per entry consistent
// with its labels (alpha = 0, beta = 1), iso-vertices moved to the interpolated crossings;
// counts simplices whose determinant is <= 0 (inverted or flat). fraction = inverted / simplices.
// It passes unless `max_fraction` is exceeded (default: report only).
TableCheckReport check_interpolated_quality(const LookupTable& table, int samples = 4,
                                            std::uint64_t seed = 1, double max_fraction = 1.0);

// Compares two tables of the same polytope and type entry by entry (the common cases of sparse
// tables) by measure and boundary, not by triangulation: interval entries by total signed volume
// (D! x) and by the vector area of their boundary on each polytope facet and on each isosurface;
// isosurface entries by the vector area of their simplices and their iso-vertex sets. With
// orientation_free (tables from generators that do not orient), volumes are compared in absolute
// value and vector areas by componentwise absolute sums (triangulation-invariant on planar
// pieces). Without orientation_free the declared orientations decide: opposite ones (positive or
// undeclared vs negative) and B's simplices are reversed before comparing; a table without
// orientation (NoOrient) is compared orientation-free; when a side is undeclared and the tables
// disagree as they are but agree on every entry once B is reversed, that is the result, the two
// following opposite conventions. The detail says which (counts["orientation_reversed"] = 1 when
// B was reversed).
// counts: compared, measure_mismatch, boundary_mismatch, vertex_set_mismatch.
TableCheckReport compare_tables(const LookupTable& a, const LookupTable& b,
                                bool orientation_free = false);

// D! x the volume of the convex hull of integer points in R^D (CGAL dD Delaunay; 0 if they span
// less than R^D). Exposed for tests.
long long hull_volume_times_factorial(int dim, const std::vector<std::vector<int>>& points);

}  // namespace tviv::validate
