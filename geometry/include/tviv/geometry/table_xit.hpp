#pragma once
// IJK's .xit XML lookup-table format, version 2 (read and write).
//
// Written layout (one element per line; whitespace-separated numbers inside elements):
//   <isotable> <version> 2.0 </version> <tableType> ISOSURFACE | IVOL </tableType>
//   <dimension> D </dimension> <simplexDimension> S </simplexDimension>
//   <poly> <vertices> <numVertices> V </numVertices> <c> x0 .. x_{D-1} </c> ... </vertices>
//          <edges> <numEdges> E </numEdges> <v> a b </v> ... </edges>
//          <facets> <numFacets> F </numFacets> <f> n v1 .. vn </f> ... </facets> </poly>
//   <isoVertices> <numVertices> N </numVertices>
//     <w> <inE> e </inE> [<L> 0|1 </L>] </w> | <w> <inV> v </inV> </w> ... </isoVertices>
//   <tableProperties> <generator> .. </generator> <orientation> .. </orientation>
//     <isovalueTies> at-or-above </isovalueTies> </tableProperties>
//   <table> <encoding> BINARY | BASE3 </encoding> <numEntries> N </numEntries>
//     <s> k c0 c1 ... </s> (k simplices of S + 1 iso-vertex indices each) ... </table>
//   </isotable>
// Entry index: sum digit(v) * base^v, vertex 0 least significant (BINARY: 1 = "+"; BASE3: 0
// below, 1 inside, 2 at or above the upper isovalue).
//
// Sparse extension (tviv; for caches): <table> holds <sparse> 1 </sparse>, numEntries counts
// the listed entries, and each <s> carries the case index as an attribute: <s case="N">.
//
// Reading accepts version 1 too (<dimension> D S </dimension>), IJK's coordinates 0/1 or 0/2,
// comments, and any vertex, edge and iso-vertex numbering: vertices are matched to tviv's
// polytope of the same family by coordinates (simplices by index order), edges by endpoints,
// iso-vertices by (edge, L) or vertex, and entry indices re-encoded in tviv's vertex order.
// Entries are kept as the file orients them (see compare_tables' orientation_free).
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
