// VTK XML writers (.vti, .vts, .vtu) and the .pvd collection writer.
// Values are written as Float32 where every value of the array is exactly a float, else Float64
// (coordinates too), so that write -> read is bit-identical;
// connectivity and offsets as Int64, cell types as UInt8. Binary data is in the machine's byte
// order, which the byte_order attribute states.
#include <limits>
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>
#include <variant>

#include "io_common.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io_vtk.hpp"

namespace tviv {
namespace {

struct OutArray {
  std::string name;
  io::ScalarType type = io::ScalarType::Float64;
  int components = 1;
  std::vector<double> values;
  std::string extra_attributes;  // e.g. NumberOfTuples="1"
};

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}


std::string native_bytes(const OutArray& a) {
  const std::size_t n = a.values.size();
  std::string out(n * io::scalar_size(a.type), '\0');
  char* p = out.data();
  for (std::size_t i = 0; i < n; ++i) {
    const double v = a.values[i];
    switch (a.type) {
      case io::ScalarType::Float64: std::memcpy(p + 8 * i, &v, 8); break;
      case io::ScalarType::Float32: {
        const auto x = static_cast<float>(v);
        std::memcpy(p + 4 * i, &x, 4);
        break;
      }
      case io::ScalarType::Int32: {
        const auto x = static_cast<std::int32_t>(v);
        std::memcpy(p + 4 * i, &x, 4);
        break;
      }
      case io::ScalarType::Int64: {
        const auto x = static_cast<std::int64_t>(v);
        std::memcpy(p + 8 * i, &x, 8);
        break;
      }
      case io::ScalarType::UInt8: p[i] = static_cast<char>(static_cast<std::uint8_t>(v)); break;
      default: throw std::logic_error("write_vtk_xml: unexpected output type");
    }
  }
  return out;
}

// Header integers in the machine's byte order (the file's byte_order attribute says which).
void put_uint(std::string& out, std::uint64_t v, bool uint64) {
  if (uint64) {
    out.append(reinterpret_cast<const char*>(&v), 8);
  } else {
    const auto x = static_cast<std::uint32_t>(v);
    out.append(reinterpret_cast<const char*>(&x), 4);
  }
}

// The header and payload of one array, as separate strings (VTK base64-encodes a compressed
// header apart from its blocks).
std::pair<std::string, std::string> binary_parts(const std::string& payload,
                                                 const VtkXmlWriteOptions& o) {
  std::string header, body;
  if (!o.zlib) {
    put_uint(header, payload.size(), o.header_uint64);
    return {header, payload};
  }
  const std::size_t bs = std::max<std::size_t>(o.block_size, 1);
  const std::size_t nblocks = (payload.size() + bs - 1) / bs;
  const std::size_t last = payload.size() % bs;
  put_uint(header, nblocks, o.header_uint64);
  put_uint(header, bs, o.header_uint64);
  put_uint(header, last, o.header_uint64);
  for (std::size_t b = 0; b < nblocks; ++b) {
    const std::size_t size = std::min(bs, payload.size() - b * bs);
    uLongf csize = compressBound(size);
    std::string block(csize, '\0');
    if (compress2(reinterpret_cast<Bytef*>(block.data()), &csize,
                  reinterpret_cast<const Bytef*>(payload.data() + b * bs), size,
                  std::clamp(o.zlib_level, 1, 9)) != Z_OK)
      throw std::runtime_error("zlib compression failed");
    block.resize(csize);
    put_uint(header, csize, o.header_uint64);
    body += block;
  }
  return {header, body};
}

class XmlDocumentWriter {
 public:
  explicit XmlDocumentWriter(const VtkXmlWriteOptions& o) : options_(o) {}

  // Writes one <DataArray> element into `xml` with the given indentation.
  void array(std::ostringstream& xml, const OutArray& a, const std::string& indent) {
    xml << indent << "<DataArray type=\"" << io::vtk_type_name(a.type) << "\"";
    if (!a.name.empty()) xml << " Name=\"" << xml_escape(a.name) << "\"";
    if (a.components != 1) xml << " NumberOfComponents=\"" << a.components << "\"";
    xml << a.extra_attributes;
    switch (options_.encoding) {
      case VtkXmlEncoding::Ascii: {
        xml << " format=\"ascii\">\n";
        for (std::size_t i = 0; i < a.values.size(); ++i) {
          if (i % 6 == 0) xml << (i ? "\n" : "") << indent << "  ";
          else xml << ' ';
          xml << io::round_trip_text(a.values[i]);
        }
        xml << "\n" << indent << "</DataArray>\n";
        return;
      }
      case VtkXmlEncoding::Base64: {
        const auto [header, body] = binary_parts(native_bytes(a), options_);
        const std::string text = options_.zlib ? io::encode_base64(header) + io::encode_base64(body)
                                               : io::encode_base64(header + body);
        xml << " format=\"binary\">\n" << indent << "  " << text << "\n"
            << indent << "</DataArray>\n";
        return;
      }
      case VtkXmlEncoding::AppendedRaw:
      case VtkXmlEncoding::AppendedBase64: {
        const auto [header, body] = binary_parts(native_bytes(a), options_);
        xml << " format=\"appended\" offset=\"" << appended_.size() << "\"/>\n";
        if (options_.encoding == VtkXmlEncoding::AppendedRaw) {
          appended_ += header;
          appended_ += body;
        } else if (options_.zlib) {
          appended_ += io::encode_base64(header) + io::encode_base64(body);
        } else {
          appended_ += io::encode_base64(header + body);
        }
        return;
      }
    }
  }

  std::string finish(const std::string& body_xml, const std::string& type) const {
    std::ostringstream out;
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"" << type
        << "\" version=\"1.0\" byte_order=\""
        << (std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian")
        << "\" header_type=\"" << (options_.header_uint64 ? "UInt64" : "UInt32") << "\"";
    if (options_.zlib && options_.encoding != VtkXmlEncoding::Ascii)
      out << " compressor=\"vtkZLibDataCompressor\"";
    out << ">\n" << body_xml;
    if (options_.encoding == VtkXmlEncoding::AppendedRaw ||
        options_.encoding == VtkXmlEncoding::AppendedBase64) {
      out << "  <AppendedData encoding=\""
          << (options_.encoding == VtkXmlEncoding::AppendedRaw ? "raw" : "base64") << "\">\n   _"
          << appended_ << "\n  </AppendedData>\n";
    }
    out << "</VTKFile>\n";
    return out.str();
  }

 private:
  VtkXmlWriteOptions options_;
  std::string appended_;
};

// Float32 when every value survives the round trip through float exactly (data read from
// Float32 files, small integers), else Float64: reading back is bit-identical either way.
io::ScalarType narrowest_float(const std::vector<double>& values) {
  for (double v : values)
    if (static_cast<double>(static_cast<float>(v)) != v && !std::isnan(v))
      return io::ScalarType::Float64;
  return io::ScalarType::Float32;
}

io::ScalarType narrowest_integer(const std::vector<double>& values) {
  for (double v : values)
    if (!(v >= std::numeric_limits<std::int32_t>::min() && v <= std::numeric_limits<std::int32_t>::max()))
      return io::ScalarType::Int64;
  return io::ScalarType::Int32;
}

OutArray from_data_array(const DataArray& a) {
  return OutArray{a.name, a.integer ? narrowest_integer(a.values) : narrowest_float(a.values),
                  a.components, a.values, {}};
}

double tet_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
         u[2] * (v[0] * w[1] - v[1] * w[0]);
}

std::vector<Vec3> all_points(const Grid& grid) {
  std::vector<Vec3> pts(static_cast<std::size_t>(node_count(grid)));
  for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = node_position(grid, static_cast<std::int64_t>(i));
  return pts;
}

// Structured grid -> tetrahedra: 6 per hexahedron around its 0-7 diagonal (Freudenthal/Kuhn).
// The same pattern in every cell makes shared faces match. Each piece is oriented positively.
TetrahedralGrid tetrahedralize(const Grid& grid, std::vector<std::int64_t>& source_cell) {
  TetrahedralGrid t;
  t.points = all_points(grid);
  const std::int64_t cells = cell_count(grid);
  static const int paths[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
  std::int64_t v[8];
  for (std::int64_t c = 0; c < cells; ++c) {
    cell_nodes(grid, c, v);
    for (const auto& p : paths) {
      std::array<std::int64_t, 4> tet{v[0], v[p[0]], v[p[0] | p[1]], v[7]};
      if (tet_volume(t.points[tet[0]], t.points[tet[1]], t.points[tet[2]], t.points[tet[3]]) < 0)
        std::swap(tet[2], tet[3]);
      t.tets.push_back(tet);
      source_cell.push_back(c);
    }
  }
  return t;
}

void write_point_and_cell_data(XmlDocumentWriter& w, std::ostringstream& xml, const Dataset& data,
                               const std::vector<std::int64_t>* source_cell) {
  xml << "      <PointData>\n";
  for (const DataArray& a : data.point_arrays) w.array(xml, from_data_array(a), "        ");
  xml << "      </PointData>\n      <CellData>\n";
  for (const DataArray& a : data.cell_arrays)
    w.array(xml, from_data_array(source_cell ? io::map_cell_array(a, *source_cell) : a),
            "        ");
  xml << "      </CellData>\n";
}

void write_field_data(XmlDocumentWriter& w, std::ostringstream& xml, const Dataset& data) {
  if (!data.has_time) return;
  xml << "    <FieldData>\n";
  w.array(xml, OutArray{"TimeValue", io::ScalarType::Float64, 1, {data.time}, " NumberOfTuples=\"1\""},
          "      ");
  xml << "    </FieldData>\n";
}

void check_lengths(const Dataset& data, std::int64_t points, std::int64_t cells,
                   const std::string& target) {
  for (const DataArray& a : data.point_arrays)
    if (a.components < 1 || a.values.size() != static_cast<std::size_t>(points) * a.components)
      throw InputError(target, "array '" + a.name + "'",
                       "has " + std::to_string(a.values.size()) + " values for " +
                           std::to_string(points) + " points");
  for (const DataArray& a : data.cell_arrays)
    if (a.components < 1 || a.values.size() != static_cast<std::size_t>(cells) * a.components)
      throw InputError(target, "array '" + a.name + "'",
                       "has " + std::to_string(a.values.size()) + " values for " +
                           std::to_string(cells) + " cells");
}

}  // namespace

std::string vtk_xml_text(const Dataset& data, const std::string& extension,
                         const VtkXmlWriteOptions& options) {
  const std::string ext = io::lower(extension);
  XmlDocumentWriter w(options);
  std::ostringstream xml;
  check_lengths(data, node_count(data.grid), cell_count(data.grid), "output" + ext);
  if (ext == ".vti" || ext == ".vts") {
    const Index3 d = grid_dims(data.grid);
    std::ostringstream extent;
    extent << "0 " << d[0] - 1 << " 0 " << d[1] - 1 << " 0 " << d[2] - 1;
    if (ext == ".vti") {
      const auto* g = std::get_if<RegularGrid>(&data.grid);
      if (!g)
        throw InputError("", "output " + ext,
                         "a .vti holds a regular grid; this is " +
                             grid_kind_name(grid_kind(data.grid)) + " (write .vts or .vtu)");
      xml << "  <ImageData WholeExtent=\"" << extent.str() << "\" Origin=\""
          << io::round_trip_text(g->origin[0]) << " " << io::round_trip_text(g->origin[1]) << " "
          << io::round_trip_text(g->origin[2]) << "\" Spacing=\"" << io::round_trip_text(g->spacing[0]) << " "
          << io::round_trip_text(g->spacing[1]) << " " << io::round_trip_text(g->spacing[2])
          << "\" Direction=\"1 0 0 0 1 0 0 0 1\">\n";
      write_field_data(w, xml, data);
      xml << "    <Piece Extent=\"" << extent.str() << "\">\n";
      write_point_and_cell_data(w, xml, data, nullptr);
      xml << "    </Piece>\n  </ImageData>\n";
      return w.finish(xml.str(), "ImageData");
    }
    if (std::holds_alternative<TetrahedralGrid>(data.grid))
      throw InputError("", "output " + ext,
                       "a .vts holds a structured grid; this one is tetrahedral (write .vtu)");
    xml << "  <StructuredGrid WholeExtent=\"" << extent.str() << "\">\n";
    write_field_data(w, xml, data);
    xml << "    <Piece Extent=\"" << extent.str() << "\">\n";
    write_point_and_cell_data(w, xml, data, nullptr);
    OutArray pts{"Points", io::ScalarType::Float64, 3, {}, {}};
    for (const Vec3& p : all_points(data.grid)) pts.values.insert(pts.values.end(), p.begin(), p.end());
    pts.type = narrowest_float(pts.values);
    xml << "      <Points>\n";
    w.array(xml, pts, "        ");
    xml << "      </Points>\n    </Piece>\n  </StructuredGrid>\n";
    return w.finish(xml.str(), "StructuredGrid");
  }
  if (ext == ".vtu") {
    std::vector<std::int64_t> source_cell;
    TetrahedralGrid split;
    const TetrahedralGrid* tets = std::get_if<TetrahedralGrid>(&data.grid);
    if (!tets) {
      split = tetrahedralize(data.grid, source_cell);
      tets = &split;
    }
    xml << "  <UnstructuredGrid>\n";
    write_field_data(w, xml, data);
    xml << "    <Piece NumberOfPoints=\"" << tets->points.size() << "\" NumberOfCells=\""
        << tets->tets.size() << "\">\n";
    write_point_and_cell_data(w, xml, data, tets == &split ? &source_cell : nullptr);
    OutArray pts{"Points", io::ScalarType::Float64, 3, {}, {}};
    pts.values.reserve(3 * tets->points.size());
    for (const Vec3& p : tets->points) pts.values.insert(pts.values.end(), p.begin(), p.end());
    pts.type = narrowest_float(pts.values);
    xml << "      <Points>\n";
    w.array(xml, pts, "        ");
    xml << "      </Points>\n      <Cells>\n";
    OutArray conn{"connectivity", io::ScalarType::Int64, 1, {}, {}};
    OutArray offs{"offsets", io::ScalarType::Int64, 1, {}, {}};
    OutArray types{"types", io::ScalarType::UInt8, 1, {}, {}};
    conn.values.reserve(4 * tets->tets.size());
    for (std::size_t c = 0; c < tets->tets.size(); ++c) {
      for (std::int64_t v : tets->tets[c]) conn.values.push_back(static_cast<double>(v));
      offs.values.push_back(static_cast<double>(4 * (c + 1)));
      types.values.push_back(10);  // VTK_TETRA
    }
    w.array(xml, conn, "        ");
    w.array(xml, offs, "        ");
    w.array(xml, types, "        ");
    xml << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n";
    return w.finish(xml.str(), "UnstructuredGrid");
  }
  throw InputError("", "output " + ext, "expected .vti, .vts or .vtu");
}

void write_vtk_xml(const std::filesystem::path& file, const Dataset& data,
                   const VtkXmlWriteOptions& options) {
  std::string text;
  try {
    text = vtk_xml_text(data, file.extension().string(), options);
  } catch (const InputError& e) {
    throw InputError(file.string(), e.where(), e.detail());
  }
  write_file_atomically(file, [&](std::ostream& out) { out.write(text.data(), text.size()); });
}

namespace {
void write_collection(const std::filesystem::path& pvd,
                      const std::vector<std::pair<double, std::string>>& entries, bool parts) {
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\""
      << (std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian")
      << "\">\n  <Collection>\n";
  std::size_t part = 0;
  for (const auto& [time, file] : entries)
    xml << "    <DataSet timestep=\"" << io::round_trip_text(time) << "\" group=\"\" part=\""
        << (parts ? part++ : 0) << "\" file=\"" << xml_escape(file) << "\"/>\n";
  xml << "  </Collection>\n</VTKFile>\n";
  const std::string text = xml.str();
  write_file_atomically(pvd, [&](std::ostream& out) { out.write(text.data(), text.size()); });
}

}  // namespace

void write_pvd(const std::filesystem::path& pvd,
               const std::vector<std::pair<double, std::string>>& entries) {
  write_collection(pvd, entries, false);
}

void write_pvd_parts(const std::filesystem::path& pvd,
                     const std::vector<std::pair<double, std::string>>& entries) {
  write_collection(pvd, entries, true);
}

}  // namespace tviv
