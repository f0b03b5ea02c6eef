// VTK legacy (.vtk) writer, file format version 3.0 (the layout every VTK since 4 reads):
//   regular grid     -> DATASET STRUCTURED_POINTS (DIMENSIONS, ORIGIN, SPACING)
//   curvilinear grid -> DATASET STRUCTURED_GRID (DIMENSIONS, POINTS)
//   tetrahedral grid -> DATASET UNSTRUCTURED_GRID (POINTS, CELLS n 5n, CELL_TYPES 10)
// A stored time is dataset FIELD data "TimeValue" (what VTK's writers emit). Point and cell
// arrays: the first one-component array as SCALARS with LOOKUP_TABLE default (VTK makes it the
// active scalars), the others as one FIELD block, so that VTK's reader keeps all of them (it
// skips a second SCALARS section unless asked for all). BINARY data is big-endian, as the
// format defines; values are "float" where every value of the array is exactly a float, else
// "double", so that write -> read is bit-identical. Array names cannot hold whitespace in this
// format: VTK's writer encodes such characters as %XX and its reader decodes them; so do
// these.
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>

#include "io_common.hpp"
#include "tviv/core/error.hpp"

namespace tviv::io {
namespace {


// VTK's vtkDataWriter::EncodeString: bytes outside printable ASCII, space, '"' and '%' as %XX.
std::string encoded_name(const std::string& name) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : name) {
    if (c <= ' ' || c > '~' || c == '"' || c == '%') {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  return out.empty() ? "values" : out;
}

template <class T>
void put_big_endian(std::string& out, T value) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::little)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

class LegacyWriter {
 public:
  explicit LegacyWriter(bool binary) : binary_(binary) {}

  std::string& text() { return out_; }
  void line(const std::string& s) { out_ += s + "\n"; }

  // `values` as `type` ("float", "double" or "int"); binary: big-endian, then a newline.
  void values(const std::vector<double>& values, const std::string& type, int per_line) {
    if (binary_) {
      out_.reserve(out_.size() + values.size() * (type == "double" ? 8 : 4) + 1);
      for (double v : values) {
        if (type == "double") put_big_endian(out_, v);
        else if (type == "float") put_big_endian(out_, static_cast<float>(v));
        else put_big_endian(out_, static_cast<std::int32_t>(v));
      }
      out_ += '\n';
      return;
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      out_ += round_trip_text(values[i]);
      out_ += (i + 1) % per_line == 0 || i + 1 == values.size() ? '\n' : ' ';
    }
  }

  // POINT_DATA or CELL_DATA with its arrays (nothing when there are none).
  void attributes(const std::string& keyword, std::int64_t tuples,
                  const std::vector<DataArray>& arrays) {
    if (arrays.empty()) return;
    line(keyword + " " + std::to_string(tuples));
    std::size_t scalars = arrays.size();
    for (std::size_t i = 0; i < arrays.size() && scalars == arrays.size(); ++i)
      if (arrays[i].components == 1) scalars = i;
    if (scalars < arrays.size()) {
      const DataArray& a = arrays[scalars];
      const std::string type = exactly_floats(a.values) ? "float" : "double";
      line("SCALARS " + encoded_name(a.name) + " " + type + " 1");
      line("LOOKUP_TABLE default");
      values(a.values, type, 9);
    }
    if (arrays.size() == (scalars < arrays.size() ? 1u : 0u)) return;
    line("FIELD FieldData " + std::to_string(arrays.size() - (scalars < arrays.size() ? 1 : 0)));
    for (std::size_t i = 0; i < arrays.size(); ++i) {
      if (i == scalars) continue;
      const DataArray& a = arrays[i];
      const std::string type = exactly_floats(a.values) ? "float" : "double";
      line(encoded_name(a.name) + " " + std::to_string(a.components) + " " +
           std::to_string(tuples) + " " + type);
      values(a.values, type, 9);
    }
  }

 private:
  bool binary_;
  std::string out_;
};

void check_lengths(const std::vector<DataArray>& arrays, std::int64_t tuples,
                   const std::string& what, const std::string& target) {
  for (const DataArray& a : arrays)
    if (a.components < 1 || a.values.size() != static_cast<std::size_t>(tuples) * a.components)
      throw InputError(target, "array '" + a.name + "'",
                       "has " + std::to_string(a.values.size()) + " values for " +
                           std::to_string(tuples) + " " + what);
}

}  // namespace

bool exactly_floats(const std::vector<double>& values) {
  for (double v : values) {
    if (std::isnan(v)) continue;
    // Out of float range (and not infinite) cannot be a float; the range check comes first
    // because converting such a double to float is undefined behaviour.
    if (std::isfinite(v) && !(std::fabs(v) <= 3.4028234663852886e38)) return false;
    if (static_cast<double>(static_cast<float>(v)) != v) return false;
  }
  return true;
}

std::string vtk_legacy_bytes(const Dataset& data, bool binary, const std::string& target) {
  const std::int64_t points = node_count(data.grid), cells = cell_count(data.grid);
  check_lengths(data.point_arrays, points, "points", target);
  check_lengths(data.cell_arrays, cells, "cells", target);
  LegacyWriter w(binary);
  w.line("# vtk DataFile Version 3.0");
  w.line("tviv " + grid_kind_name(grid_kind(data.grid)) + " grid");
  w.line(binary ? "BINARY" : "ASCII");
  auto field_time = [&] {
    if (!data.has_time) return;
    w.line("FIELD FieldData 1");
    w.line("TimeValue 1 1 double");
    w.values({data.time}, "double", 1);
  };
  auto point_coordinates = [&](const std::vector<Vec3>& pts) {
    std::vector<double> xyz;
    xyz.reserve(3 * pts.size());
    for (const Vec3& p : pts) xyz.insert(xyz.end(), p.begin(), p.end());
    const std::string type = exactly_floats(xyz) ? "float" : "double";
    w.line("POINTS " + std::to_string(pts.size()) + " " + type);
    w.values(xyz, type, 9);
  };
  if (const auto* g = std::get_if<RegularGrid>(&data.grid)) {
    w.line("DATASET STRUCTURED_POINTS");
    field_time();
    w.line("DIMENSIONS " + std::to_string(g->dims[0]) + " " + std::to_string(g->dims[1]) + " " +
           std::to_string(g->dims[2]));
    w.line("ORIGIN " + round_trip_text(g->origin[0]) + " " + round_trip_text(g->origin[1]) + " " +
           round_trip_text(g->origin[2]));
    w.line("SPACING " + round_trip_text(g->spacing[0]) + " " + round_trip_text(g->spacing[1]) + " " +
           round_trip_text(g->spacing[2]));
  } else if (const auto* c = std::get_if<CurvilinearGrid>(&data.grid)) {
    w.line("DATASET STRUCTURED_GRID");
    field_time();
    w.line("DIMENSIONS " + std::to_string(c->dims[0]) + " " + std::to_string(c->dims[1]) + " " +
           std::to_string(c->dims[2]));
    point_coordinates(c->points);
  } else {
    const auto& t = std::get<TetrahedralGrid>(data.grid);
    // Version 3.0 cell lists are 32-bit ints.
    if (t.points.size() > 0x7fffffffu || 5 * t.tets.size() > 0x7fffffffu)
      throw InputError(target, "grid",
                       "too large for the legacy format's 32-bit cell lists (write .vtu)");
    w.line("DATASET UNSTRUCTURED_GRID");
    field_time();
    point_coordinates(t.points);
    std::vector<double> list;
    list.reserve(5 * t.tets.size());
    for (const auto& tet : t.tets) {
      list.push_back(4);
      for (std::int64_t v : tet) list.push_back(static_cast<double>(v));
    }
    w.line("CELLS " + std::to_string(t.tets.size()) + " " + std::to_string(list.size()));
    w.values(list, "int", 5);
    w.line("CELL_TYPES " + std::to_string(t.tets.size()));
    w.values(std::vector<double>(t.tets.size(), 10.0), "int", 1);  // VTK_TETRA
  }
  w.attributes("POINT_DATA", points, data.point_arrays);
  w.attributes("CELL_DATA", cells, data.cell_arrays);
  return std::move(w.text());
}

}  // namespace tviv::io
