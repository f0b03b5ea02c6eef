// NRRD writer (format NRRD0004, http://teem.sourceforge.net/nrrd/format.html): one point array
// of a regular grid, as "type: float" where every value is exactly a float, else "double"
// (bit-identical on reading back), in the machine's byte order ("endian" says which), raw or
// gzip-encoded. A one-component array is a 3D nrrd; an array of c components a 4D nrrd whose
// first (fastest) axis holds them ("kinds: vector domain domain domain"), which is how the
// reader reads a 4D nrrd. Geometry as "space dimension: 3", axis-aligned "space directions"
// and "space origin". A stored time is the key/value pair "time:=" (a comment to other
// readers).
//   .nrrd: header and data in one file (the data after the blank line);
//   .nhdr: the header alone, naming its data file "data file: STEM.raw" (".raw.gz" for gzip)
//          beside it; both are written, the data first, each atomically.
#include <zlib.h>

#include <bit>
#include <charconv>
#include <cstring>

#include "io_common.hpp"
#include "tviv/core/error.hpp"

namespace tviv::io {
namespace {


// A gzip stream (deflate with a gzip wrapper: windowBits 15 + 16), level 6 (gzip's default).
std::string gzip_bytes(const std::string& raw, const std::string& target) {
  z_stream zs{};
  if (deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw InputError(target, "gzip", "zlib could not start a gzip stream");
  std::string out(deflateBound(&zs, static_cast<uLong>(raw.size())) + 32, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
  zs.avail_in = static_cast<uInt>(raw.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&zs, Z_FINISH);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  if (rc != Z_STREAM_END) throw InputError(target, "gzip", "zlib could not compress the data");
  return out;
}

}  // namespace

NrrdParts nrrd_parts(const Dataset& data, const NrrdWriteOptions& options,
                     const std::string& target) {
  const auto* g = std::get_if<RegularGrid>(&data.grid);
  if (!g)
    throw InputError(target, "grid",
                     "a NRRD file holds a regular grid; this one is " +
                         grid_kind_name(grid_kind(data.grid)) + " (write .vts, .vtu or .vtk)");
  if (data.point_arrays.size() != 1) {
    std::string names;
    for (const DataArray& a : data.point_arrays) names += (names.empty() ? "" : ", ") + a.name;
    throw InputError(target, "arrays",
                     "a NRRD file holds one point array; this data has " +
                         std::to_string(data.point_arrays.size()) +
                         (names.empty() ? "" : " (" + names + ")") + ": choose one (--array NAME)");
  }
  if (options.encoding != "raw" && options.encoding != "gzip")
    throw InputError(target, "encoding",
                     "unknown NRRD encoding '" + options.encoding + "'; expected raw or gzip");
  const DataArray& a = data.point_arrays.front();
  const std::int64_t nodes = node_count(data.grid);
  if (a.components < 1 || a.values.size() != static_cast<std::size_t>(nodes) * a.components)
    throw InputError(target, "array '" + a.name + "'",
                     "has " + std::to_string(a.values.size()) + " values for " +
                         std::to_string(nodes) + " points");
  if (a.components > 64)
    throw InputError(target, "array '" + a.name + "'",
                     "has " + std::to_string(a.components) +
                         " components; a NRRD vector axis is written for at most 64");
  const bool as_float = exactly_floats(a.values);
  NrrdParts parts;
  parts.data.resize(a.values.size() * (as_float ? 4 : 8));
  char* p = parts.data.data();
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    if (as_float) {
      const auto x = static_cast<float>(a.values[i]);
      std::memcpy(p + 4 * i, &x, 4);
    } else {
      std::memcpy(p + 8 * i, &a.values[i], 8);
    }
  }
  if (options.encoding == "gzip") parts.data = gzip_bytes(parts.data, target);

  const bool vector = a.components > 1;
  std::string h = "NRRD0004\n";
  h += "# Complete NRRD file format specification at:\n";
  h += "# http://teem.sourceforge.net/nrrd/format.html\n";
  std::string shown = a.name;  // a comment line: no line breaks in it
  for (char& c : shown)
    if (static_cast<unsigned char>(c) < ' ') c = '?';
  h += "# written by tviv; array '" + shown + "'\n";
  h += std::string("type: ") + (as_float ? "float" : "double") + "\n";
  h += std::string("dimension: ") + (vector ? "4" : "3") + "\n";
  // sizes before "space dimension": VTK's reader takes as many sizes as the last dimension
  // field it has read said, so a 4D nrrd's sizes after "space dimension: 3" lose one.
  h += "sizes:";
  if (vector) h += " " + std::to_string(a.components);
  for (int ax = 0; ax < 3; ++ax) h += " " + std::to_string(g->dims[ax]);
  h += "\nspace dimension: 3\n";
  h += "space directions:";
  if (vector) h += " none";
  for (int ax = 0; ax < 3; ++ax) {
    h += " (";
    for (int c = 0; c < 3; ++c) h += (c ? "," : "") + round_trip_text(c == ax ? g->spacing[ax] : 0.0);
    h += ")";
  }
  h += std::string("\nkinds: ") + (vector ? "vector " : "") + "domain domain domain\n";
  h += std::string("endian: ") + (std::endian::native == std::endian::little ? "little" : "big") + "\n";
  h += "encoding: " + options.encoding + "\n";
  h += "space origin: (" + round_trip_text(g->origin[0]) + "," + round_trip_text(g->origin[1]) + "," +
       round_trip_text(g->origin[2]) + ")\n";
  if (!options.data_file.empty()) h += "data file: " + options.data_file + "\n";
  if (data.has_time) h += "time:=" + round_trip_text(data.time) + "\n";
  parts.header = h + "\n";  // the blank line ends the header
  return parts;
}

}  // namespace tviv::io
