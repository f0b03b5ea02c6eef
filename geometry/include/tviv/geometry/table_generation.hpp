#pragma once
// Generating lookup-table entries by the convex-hull construction (Bhaniramka, Wenger, Crawfis),
// exactly, in any dimension.
//
// Isosurface entry of a polytope Q with labels +/- (bit v of the case code set = vertex v is +):
// the positive vertices and the midpoints of the bipolar edges are inserted one at a time into a
// CGAL dD Triangulation (a placing triangulation), in increasing "colex" order: coordinates
// compared from the LAST axis to the first (for a cube this is the base-3 number
// sum_j c_j 3^j of the coordinates c_j in {0, 1, 2}). That order restricted to a face of Q
// depends only on the face's points and on the relative order of its vertex indices, so two cells
// that share a face (translated cubes; simplices or prisms whose local vertex order follows one
// global vertex order) triangulate it identically. The entry's simplices are the hull facets that
// do not lie in a facet of Q (decided combinatorially: all their points on one facet of Q).
// No points (all vertices -, or all + for an isosurface) gives an empty entry; a nonempty point
// set always spans R^D (a + vertex and the points on its edges), so a flat one is a logic error
// (std::logic_error naming the case), never an empty entry.
//
// Interval entry of Q (digits 0/1/2, see table_entry.hpp): the isosurface entry of
// make_prism(Q) = Q x [0,1] for F(x, w) = f(x) - (alpha (1 - w) + beta w), so vertex (v, layer 0)
// is + iff digit(v) >= 1 and (v, layer 1) is + iff digit(v) == 2, projected along w: an
// iso-vertex on a layer-0 edge e is code 2e (alpha), on a layer-1 edge 2e + 1 (beta), on the
// vertical edge of v code 2E + v.
//
// Orientation:
//   isosurface simplex (p0..p_{D-1}) in R^D: det(p1 - p0, ..., p_{D-1} - p0, x - p0) > 0 for x
//     on the + side (f >= isovalue), positions at edge midpoints (D = 1: single points, which
//     carry no orientation);
//   interval simplex (p0..pD) in R^D: det(p1 - p0, ..., pD - p0) > 0 at midpoint positions. Where
//     that determinant is 0 (a simplex that is vertical in Q x [0,1]: it holds the alpha and beta
//     iso-vertices of one edge, which share the midpoint), the orientation is the one induced by
//     the lifted isosurface, which is what makes it positive once the iso-vertices are moved to
//     their interpolated positions.
// Every entry is canonical: each simplex's codes sorted ascending (the last two swapped when
// that sort was an odd permutation), simplices sorted lexicographically.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tviv/geometry/interval_table.hpp"
#include "tviv/geometry/polytope.hpp"
#include "tviv/geometry/table_entry.hpp"

namespace tviv {

enum class TableType : std::uint8_t { isosurface = 0, interval = 1 };

// Kernel tags for the template interface (each maps to a CGAL dD kernel inside the library, so
// that CGAL's dD headers stay out of this header).
struct HullFilteredExactKernel {  // CGAL::Epick_d
  static constexpr TableKernel id = TableKernel::filtered_exact;
};
struct HullExactKernel {  // CGAL::Epeck_d
  static constexpr TableKernel id = TableKernel::exact;
};
struct HullNaiveDoubleKernel {  // double arithmetic without filter
  static constexpr TableKernel id = TableKernel::naive_double;
};

const char* to_string(TableKernel kernel);
const char* to_string(TableType type);
TableKernel table_kernel_from_string(const std::string& name);  // InputError if unknown

// Number of cases: 2^V (isosurface) or 3^V (interval) for V polytope vertices.
std::uint64_t case_count(const Polytope& polytope, TableType type);
// Iso-vertex code count: E (isosurface) or 2E + V (interval).
int iso_vertex_count(const Polytope& polytope, TableType type);

// Positions of the iso-vertices, in the polytope's coordinates (vertices at 0/2): the midpoint
// of the edge (or the vertex itself, for interval codes 2E + v). Integers.
std::vector<std::vector<int>> iso_vertex_midpoints(const Polytope& polytope, TableType type);

// Digits of an interval case code (base 3, vertex 0 least significant) or bits of an isosurface
// case code.
std::vector<int> case_digits(const Polytope& polytope, TableType type, std::uint64_t case_code);
std::uint64_t case_code_of(const std::vector<int>& digits, TableType type);

// Makes entries of one (polytope, type) with one kernel. Precomputes what all cases share;
// generate() is const and thread-safe (each call owns its triangulation).
class EntryGenerator {
 public:
  EntryGenerator(const Polytope& polytope, TableType type,
                 TableKernel kernel = TableKernel::filtered_exact);
  ~EntryGenerator();
  EntryGenerator(EntryGenerator&&) noexcept;
  EntryGenerator& operator=(EntryGenerator&&) noexcept;

  const Polytope& polytope() const;
  TableType type() const;
  TableKernel kernel() const;
  std::uint64_t case_count() const;
  TableEntry generate(std::uint64_t case_code) const;  // InputError if case_code out of range

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Template interface: the kernel as a type (explicitly instantiated for the three tags).
template <class KernelTag>
TableEntry generate_entry(const Polytope& polytope, TableType type, std::uint64_t case_code);

// How a table's simplices are oriented, as its file declares it (IJK's isoPolyOrientation):
//   positive: tviv's convention (see "Orientation" above); IJK's PositiveOrient (isosurface
//     normals toward the + side; interval simplices of positive determinant);
//   negative: every simplex the other way (IJK's NegativeOrient, as IJK's published tables);
//   unoriented: the file says its simplices carry no orientation (IJK's NoOrient);
//   undeclared: the file does not say; read as positive (tviv's convention).
enum class TableOrientation : std::uint8_t { positive, negative, unoriented, undeclared };
const char* to_string(TableOrientation orientation);  // "positive", ...

// A lookup table: complete (case_codes empty; entries[i] is case i) or sparse (entries[i] is
// case case_codes[i], codes increasing), e.g. the entries a lazy cache holds.
struct LookupTable {
  TableType type = TableType::interval;
  TableOrientation orientation = TableOrientation::positive;  // tviv generates positive tables
  Polytope polytope;
  std::string generator;  // who made it (free text: "tviv Epick_d", "IJK ...")
  std::vector<std::uint64_t> case_codes;
  std::vector<TableEntry> entries;
  bool complete() const { return case_codes.empty(); }
  std::uint64_t code_of(std::size_t i) const { return complete() ? i : case_codes[i]; }
};

// Reverses every simplex (its last two codes swapped) and the declared orientation: positive
// (or undeclared) <-> negative; an unoriented table stays unoriented.
void reverse_orientation(LookupTable& table);

// Generates every entry in parallel with oneTBB; bit-identical at any thread count.
LookupTable generate_table(const Polytope& polytope, TableType type,
                           TableKernel kernel = TableKernel::filtered_exact);

// Bytes an entry takes in memory (object + simplex array), as the caches count it.
std::size_t entry_bytes(const TableEntry& entry);

// 64-bit FNV-1a checksum over the canonical content of a table (type, polytope, codes,
// entries); equal tables give equal checksums.
std::uint64_t table_checksum(const LookupTable& table);

}  // namespace tviv
