#pragma once
// IJK's .xit XML lookup-table format, version 2 (read and write).
//
// Written as IJK's reader takes it (its read_xit_V2_data reads these elements in this order and
// skips any element it does not know; rafewenger/ijkPublic, src/ijkMCtable/ijkMCtable_xitIO.cpp),
// one element per line, whitespace-separated numbers inside elements:
//   <isotable> <version> 2.0 </version> <creationDate> YYYY-MM-DD </creationDate>
//   <tableType> ISOSURFACE | IVOL </tableType> <dimension> D S </dimension>  (S: simplex dim)
//   <poly> <polyShape> Cube | Simplex | SimplexPrism </polyShape>
//          <vertices> <numVertices> V </numVertices> <c> x0 .. x_{D-1} </c> ... </vertices>
//          <edges> <numEdges> E </numEdges> <v> a b </v> ... </edges>
//          <facets> <numFacets> F </numFacets> <f> n v1 .. vn </f> ... </facets> </poly>
//   <isoVertices> <numVertices> N </numVertices>
//     <w> <inE> e </inE> [<L> 0|1 </L>] </w> | <w> <inV> v </inV> </w> ... </isoVertices>
//   <table> <encoding> BINARY | BASE3 </encoding>
//     <tableProperties> <polyVertexLabelType> NegPos | NegStarPos </polyVertexLabelType>
//       <triangulationType> ConvexHull </triangulationType>
//       <separationType> SeparateNeg </separationType>
//       <isoPolyOrientation> PositiveOrient | NegativeOrient | NoOrient </isoPolyOrientation>
//       tviv's own, which IJK skips: <generator> .. </generator> <orientation> .. </orientation>
//       <isovalueTies> at-or-above </isovalueTies> </tableProperties>
//     <numEntries> N </numEntries>
//     <s> k c0 c1 ... </s> (k simplices of S + 1 iso-vertex indices each) ... </table>
//   </isotable>
// Edges, facets and iso-vertices are numbered as IJK numbers them (polytope.hpp has tviv's
// orders): cube edges by IJK's order (0,1), (0,2), (1,3), (2,3), (0,4), ..., iso-vertex 2e + L on
// IJK's edge e, then 2E + v at vertex v; vertices and entry indices are the same in both. So
// IJK's ijkdiffMCtable compares a tviv table with one of IJK's. The creation date is today's
// (UTC), or SOURCE_DATE_EPOCH's when set, for reproducible files.
// Entry index: sum digit(v) * base^v, vertex 0 least significant (BINARY: 1 = "+"; BASE3: 0
// below, 1 inside, 2 at or above the upper isovalue).
//
// Sparse extension (tviv; for caches): <table> holds <sparse> 1 </sparse>, numEntries counts
// the listed entries, and each <s> carries the case index as an attribute: <s case="N">. (IJK's
// reader does not know it: such a file is for tviv only.)
//
// Reading accepts this layout, the one tviv wrote before (<dimension> D </dimension> with
// <simplexDimension>, no creationDate or polyShape, properties at the top), version 1
// (<dimension> D S </dimension>), IJK's coordinates 0/1 or 0/2, comments, and any vertex, edge
// and iso-vertex numbering: vertices are matched to tviv's polytope of the same family by
// coordinates (simplices by index order; polyShape SimplexPrism prefers the prism), edges by
// endpoints, iso-vertices by (edge, L) or vertex, and entry indices re-encoded in tviv's vertex
// order. Entries are kept as the file orients them; LookupTable::orientation says how the file
// declares that (isoPolyOrientation; a tviv file of the earlier layout: positive; none:
// undeclared), and the table validators check against the declared orientation.
// Every problem throws InputError naming the file and line.
#include <filesystem>
#include <iosfwd>
#include <string>

#include "tviv/geometry/table_generation.hpp"

namespace tviv {

void write_xit(std::ostream& out, const LookupTable& table);
void write_xit(const std::filesystem::path& file, const LookupTable& table);  // atomic

LookupTable read_xit(const std::filesystem::path& file);
LookupTable read_xit_text(const std::string& text, const std::string& source_name);

// Reads a table from a .xit file or a tviv table cache file (by content).
LookupTable read_table_file(const std::filesystem::path& file);

}  // namespace tviv
