// VTK legacy (.vtk) reader: STRUCTURED_POINTS, STRUCTURED_GRID and UNSTRUCTURED_GRID, ASCII or
// BINARY (big-endian, as the format defines), with POINT_DATA / CELL_DATA attributes (SCALARS
// with LOOKUP_TABLE, VECTORS, NORMALS, TENSORS, TEXTURE_COORDINATES, COLOR_SCALARS, FIELD) and
// dataset FIELD data (TimeValue). CELLS in both the classic layout (n, ids per cell) and the
// version 5.1 layout (OFFSETS and CONNECTIVITY arrays). Array names are %XX-decoded as VTK's.
#include <cmath>
#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "io_common.hpp"
#include "tviv/core/error.hpp"

namespace tviv::io {
namespace {

class LegacyParser {
 public:
  LegacyParser(std::string source, std::string bytes)
      : source_(std::move(source)), bytes_(std::move(bytes)) {}

  // Reads the three header lines; returns true for BINARY.
  bool header() {
    const std::string first = line();
    if (first.rfind("# vtk DataFile Version", 0) != 0)
      throw InputError(source_, at_line(1),
                       "expected '# vtk DataFile Version x.x' (not a VTK legacy file)");
    if (pos_ >= bytes_.size()) throw InputError(source_, at_line(2), "truncated after the magic line");
    line();  // title
    const std::string kind = lower(trim(line()));
    if (kind != "ascii" && kind != "binary")
      throw InputError(source_, at_line(3), "expected ASCII or BINARY, found '" + kind + "'");
    binary_ = kind == "binary";
    return binary_;
  }

  // The next whitespace-separated token, or "" at the end of the file.
  std::string token() {
    skip_space();
    const std::size_t start = pos_;
    while (pos_ < bytes_.size() && !is_space(bytes_[pos_])) ++pos_;
    last_token_ = start;
    return bytes_.substr(start, pos_ - start);
  }
  std::string peek() {
    const std::size_t save = pos_;
    std::string t = token();
    pos_ = save;
    return t;
  }
  std::string keyword() { return lower(token()); }

  std::int64_t integer(const std::string& what, std::int64_t max = std::int64_t{1} << 40) {
    const std::string t = token();
    double v;
    if (t.empty()) throw error_here("truncated: expected " + what);
    // Range first: converting an out-of-range double (or NaN) to int64 is undefined behaviour.
    if (!parse_double(t, v) || !(v >= 0 && v <= static_cast<double>(max)) || v != std::floor(v))
      throw error_here("expected " + what + " (a non-negative integer), found '" + t + "'");
    return static_cast<std::int64_t>(v);
  }
  double real(const std::string& what) {
    const std::string t = token();
    double v;
    if (t.empty()) throw error_here("truncated: expected " + what);
    if (!parse_double(t, v)) throw error_here("expected " + what + ", found '" + t + "'");
    return v;
  }

  // Reads `count` values of the VTK legacy type `type` (ASCII text or big-endian binary).
  std::vector<double> values(std::uint64_t count, const std::string& type_name) {
    const std::string type = lower(type_name);
    const std::optional<ScalarType> t = legacy_type(type);
    if (!t) throw error_here("unsupported data type '" + type_name + "'");
    if (count > (std::uint64_t{1} << 40)) throw error_here("absurd value count");
    if (!binary_) {
      std::vector<double> out;
      out.reserve(std::min<std::uint64_t>(count, (bytes_.size() - pos_) / 2 + 1));
      for (std::uint64_t i = 0; i < count; ++i) {
        skip_space();
        if (pos_ >= bytes_.size())
          throw error_here("truncated: expected " + std::to_string(count) + " values, found " +
                           std::to_string(i));
        const std::string t = token();
        double v;
        if (!parse_double(t, v))
          throw error_here("expected " + std::to_string(count) + " " + type_name + " values; value " +
                           std::to_string(i) + " is '" + t.substr(0, 40) +
                           "' (truncated, or a wrong count?)");
        out.push_back(v);
      }
      return out;
    }
    // Binary data starts after the newline that ends the keyword line.
    while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
    if (pos_ < bytes_.size()) ++pos_;
    const std::uint64_t need = count * scalar_size(*t);
    if (need > bytes_.size() - pos_)
      throw InputError(source_, at_byte(pos_),
                       "truncated: " + std::to_string(count) + " " + type_name + " values need " +
                           std::to_string(need) + " bytes, " +
                           std::to_string(bytes_.size() - pos_) + " remain");
    std::vector<double> out = convert_to_double(
        reinterpret_cast<const unsigned char*>(bytes_.data() + pos_), count, *t, true);
    pos_ += need;
    return out;
  }

  // Skips a METADATA block: lines up to the first empty line. At the end of the file the block
  // must be complete (its INFORMATION count of NAME entries, each with a DATA line), so that a
  // file cut inside it is reported, not taken as whole.
  void skip_metadata() {
    while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;  // rest of the METADATA line
    if (pos_ < bytes_.size()) ++pos_;
    const std::size_t start = pos_;
    long long declared = -1, names = 0, data = 0;
    while (pos_ < bytes_.size()) {
      const std::string l = trim(line());
      if (l.empty()) return;
      if (l.rfind("INFORMATION", 0) == 0) declared = std::atoll(l.c_str() + 11);
      if (l.rfind("NAME", 0) == 0) ++names;
      if (l.rfind("DATA", 0) == 0) ++data;
    }
    if (declared < 0 || names != declared || data != declared)
      throw InputError(source_, at_line(line_of(start)), "truncated inside a METADATA block");
  }

  InputError error_here(const std::string& what) const {
    return InputError(source_, at_line(line_of(last_token_)), what);
  }
  const std::string& source() const { return source_; }
  bool binary() const { return binary_; }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }
  void skip_space() {
    while (pos_ < bytes_.size() && is_space(bytes_[pos_])) ++pos_;
  }
  std::string line() {
    const std::size_t start = pos_;
    while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
    std::string l = bytes_.substr(start, pos_ - start);
    if (pos_ < bytes_.size()) ++pos_;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    return l;
  }
  std::uint64_t line_of(std::size_t pos) const {
    return 1 + static_cast<std::uint64_t>(
                   std::count(bytes_.begin(), bytes_.begin() + std::min(pos, bytes_.size()), '\n'));
  }
  static std::optional<ScalarType> legacy_type(const std::string& t) {
    if (t == "unsigned_char") return ScalarType::UInt8;
    if (t == "char" || t == "signed_char") return ScalarType::Int8;
    if (t == "short") return ScalarType::Int16;
    if (t == "unsigned_short") return ScalarType::UInt16;
    if (t == "int" || t == "vtkidtype") return ScalarType::Int32;  // VTK writes vtkIdType as int
    if (t == "unsigned_int") return ScalarType::UInt32;
    if (t == "long" || t == "vtktypeint64") return ScalarType::Int64;  // VTK: 8-byte long (LP64)
    if (t == "unsigned_long" || t == "vtktypeuint64") return ScalarType::UInt64;
    if (t == "float" || t == "vtktypefloat32") return ScalarType::Float32;
    if (t == "double" || t == "vtktypefloat64") return ScalarType::Float64;
    if (t == "vtktypeint8") return ScalarType::Int8;
    if (t == "vtktypeuint8") return ScalarType::UInt8;
    if (t == "vtktypeint16") return ScalarType::Int16;
    if (t == "vtktypeuint16") return ScalarType::UInt16;
    if (t == "vtktypeint32") return ScalarType::Int32;
    if (t == "vtktypeuint32") return ScalarType::UInt32;
    return std::nullopt;
  }

  std::string source_;
  std::string bytes_;
  std::size_t pos_ = 0;
  std::size_t last_token_ = 0;
  bool binary_ = false;
};

std::vector<std::int64_t> to_indices(LegacyParser& p, const std::vector<double>& v,
                                     const std::string& what) {
  std::vector<std::int64_t> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!(v[i] >= 0 && v[i] < 9007199254740992.0))
      throw p.error_here(what + " entry " + std::to_string(i) + " is not a valid index");
    out[i] = static_cast<std::int64_t>(v[i]);
  }
  return out;
}

// Array names as VTK's writer encodes them: a byte that would break the token (whitespace,
// '"', '%', non-ASCII) as %XX. Decoded as vtkDataReader does; a '%' not followed by two hex
// digits is kept as it is.
std::string decoded_name(const std::string& name) {
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  std::string out;
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (name[i] == '%' && i + 2 < name.size() && hex(name[i + 1]) >= 0 && hex(name[i + 2]) >= 0) {
      out += static_cast<char>(hex(name[i + 1]) * 16 + hex(name[i + 2]));
      i += 2;
    } else {
      out += name[i];
    }
  }
  return out;
}

std::vector<Vec3> to_points(const std::vector<double>& v) {
  std::vector<Vec3> pts(v.size() / 3);
  for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return pts;
}

}  // namespace

Dataset read_vtk_legacy(const std::filesystem::path& file, const ReadOptions& options) {
  LegacyParser p(file.string(), read_file(file));
  p.header();
  if (p.keyword() != "dataset") throw p.error_here("expected DATASET");
  const std::string kind_token = p.token();
  const std::string kind = lower(kind_token);
  if (kind != "structured_points" && kind != "structured_grid" && kind != "unstructured_grid")
    throw p.error_here("unsupported DATASET '" + kind_token +
                       "'; expected STRUCTURED_POINTS, STRUCTURED_GRID or UNSTRUCTURED_GRID");
  Dataset data;
  Index3 dims{0, 0, 0};
  bool have_dims = false;
  Vec3 origin{0, 0, 0}, spacing{1, 1, 1};
  std::vector<Vec3> points;
  bool have_points = false;
  std::vector<std::int64_t> types, connectivity, offsets;
  bool have_cells = false, have_types = false;
  CellsToTets tets;
  bool grid_built = false;
  std::vector<std::pair<std::string, int>> available;

  // Where attribute data goes: 0 = none yet, 1 = POINT_DATA, 2 = CELL_DATA.
  int section = 0;
  std::int64_t section_count = 0;
  std::vector<DataArray> raw_cell_arrays;

  auto build_grid = [&] {
    if (grid_built) return;
    if (kind == "structured_points") {
      if (!have_dims) throw p.error_here("STRUCTURED_POINTS without DIMENSIONS");
      data.grid = RegularGrid{dims, origin, spacing};
    } else if (kind == "structured_grid") {
      if (!have_dims || !have_points) throw p.error_here("STRUCTURED_GRID needs DIMENSIONS and POINTS");
      if (static_cast<std::int64_t>(points.size()) != dims[0] * dims[1] * dims[2])
        throw p.error_here("POINTS count " + std::to_string(points.size()) +
                           " does not match DIMENSIONS product " +
                           std::to_string(dims[0] * dims[1] * dims[2]));
      data.grid = CurvilinearGrid{dims, points};
    } else {
      if (!have_points || !have_cells || !have_types)
        throw p.error_here("UNSTRUCTURED_GRID needs POINTS, CELLS and CELL_TYPES");
      tets = cells_to_tets(types, connectivity, offsets, points, p.source());
      data.grid = TetrahedralGrid{points, tets.tets};
      data.warnings.insert(data.warnings.end(), tets.warnings.begin(), tets.warnings.end());
    }
    grid_built = true;
  };
  auto file_cell_count = [&]() -> std::int64_t {
    if (kind == "unstructured_grid") return static_cast<std::int64_t>(types.size());
    return cell_count(data.grid);
  };
  auto store = [&](DataArray array) {
    array.name = decoded_name(array.name);
    if (section == 1) {
      available.emplace_back(array.name, array.components);
      if (wants_array(options, array.name)) data.point_arrays.push_back(std::move(array));
    } else if (!options.grid_only && options.array.empty()) {
      raw_cell_arrays.push_back(std::move(array));
    }
  };
  auto attribute = [&](const std::string& name, int components, const std::string& type) {
    std::vector<double> v = p.values(static_cast<std::uint64_t>(section_count) * components, type);
    store(DataArray{name, components, std::move(v)});
  };
  auto read_field = [&](bool dataset_level) {
    p.token();  // field name
    const std::int64_t n = p.integer("the number of FIELD arrays", 1 << 20);
    for (std::int64_t a = 0; a < n; ++a) {
      std::string name = p.token();
      if (lower(name) == "null_array") continue;
      const std::int64_t comps = p.integer("the number of components", 1024);
      const std::int64_t tuples = p.integer("the number of tuples");
      const std::string type = p.token();
      if (comps < 1) throw p.error_here("FIELD array needs at least 1 component");
      if (!dataset_level && tuples != section_count)
        throw p.error_here("array length mismatch: FIELD array '" + name + "' has " +
                           std::to_string(tuples) + " tuples, the section has " +
                           std::to_string(section_count));
      std::vector<double> v = p.values(static_cast<std::uint64_t>(tuples * comps), type);
      if (lower(p.peek()) == "metadata") {
        p.token();
        p.skip_metadata();
      }
      if (dataset_level) {
        if (name == "TimeValue" && !v.empty()) {
          data.time = v[0];
          data.has_time = true;
        }
        continue;
      }
      store(DataArray{name, static_cast<int>(comps), std::move(v)});
    }
  };

  for (std::string kw = p.keyword(); !kw.empty(); kw = p.keyword()) {
    if (kw == "dimensions") {
      for (int a = 0; a < 3; ++a) dims[a] = p.integer("a dimension", std::int64_t{1} << 40);
      checked_node_count(dims, p.source());
      have_dims = true;
    } else if (kw == "origin") {
      for (int a = 0; a < 3; ++a) origin[a] = p.real("an origin coordinate");
    } else if (kw == "spacing" || kw == "aspect_ratio") {
      for (int a = 0; a < 3; ++a) spacing[a] = p.real("a spacing");
    } else if (kw == "points") {
      const std::int64_t n = p.integer("the number of points", std::int64_t{1} << 34);
      const std::string type = p.token();
      points = to_points(p.values(static_cast<std::uint64_t>(n) * 3, type));
      have_points = true;
    } else if (kw == "cells") {
      const std::int64_t n = p.integer("the number of cells", std::int64_t{1} << 34);
      const std::int64_t size = p.integer("the CELLS size", std::int64_t{1} << 36);
      if (lower(p.peek()) == "offsets") {  // version 5.1: OFFSETS n, CONNECTIVITY size
        p.token();
        const std::string otype = p.token();
        offsets = to_indices(p, p.values(static_cast<std::uint64_t>(n), otype), "OFFSETS");
        if (p.keyword() != "connectivity") throw p.error_here("expected CONNECTIVITY");
        const std::string ctype = p.token();
        connectivity = to_indices(p, p.values(static_cast<std::uint64_t>(size), ctype), "CONNECTIVITY");
        if (offsets.empty()) offsets.push_back(0);
        for (std::size_t c = 1; c < offsets.size(); ++c)
          if (offsets[c] < offsets[c - 1]) throw p.error_here("OFFSETS must not decrease");
      } else {
        const auto list = to_indices(p, p.values(static_cast<std::uint64_t>(size), "int"), "CELLS");
        offsets.assign(1, 0);
        connectivity.clear();
        std::size_t i = 0;
        for (std::int64_t c = 0; c < n; ++c) {
          if (i >= list.size()) throw p.error_here("CELLS list ends before cell " + std::to_string(c));
          const std::int64_t k = list[i++];
          if (k > static_cast<std::int64_t>(list.size() - i))
            throw p.error_here("CELLS list ends inside cell " + std::to_string(c));
          connectivity.insert(connectivity.end(), list.begin() + i, list.begin() + i + k);
          i += k;
          offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
        }
        if (i != list.size())
          throw p.error_here("CELLS size " + std::to_string(size) + " does not match its " +
                             std::to_string(n) + " cells");
      }
      have_cells = true;
    } else if (kw == "cell_types") {
      const std::int64_t n = p.integer("the number of cell types", std::int64_t{1} << 34);
      if (!have_cells || n + 1 != static_cast<std::int64_t>(offsets.size()))
        throw p.error_here("CELL_TYPES count " + std::to_string(n) +
                           " does not match the CELLS count");
      types = to_indices(p, p.values(static_cast<std::uint64_t>(n), "int"), "CELL_TYPES");
      have_types = true;
    } else if (kw == "point_data" || kw == "cell_data") {
      build_grid();
      section = kw == "point_data" ? 1 : 2;
      section_count = p.integer("the number of tuples");
      const std::int64_t expected = section == 1 ? node_count(data.grid) : file_cell_count();
      if (section_count != expected)
        throw p.error_here("array length mismatch: " + kw + " " + std::to_string(section_count) +
                           " but the grid has " + std::to_string(expected));
    } else if (kw == "field") {
      read_field(section == 0);
    } else if (kw == "metadata") {
      p.skip_metadata();
    } else if (section == 0) {
      throw p.error_here("unexpected keyword '" + kw + "' in the geometry section");
    } else if (kw == "scalars") {
      const std::string name = p.token();
      const std::string type = p.token();
      int comps = 1;
      if (const std::string next = p.peek(); !next.empty() && std::isdigit(static_cast<unsigned char>(next[0])))
        comps = static_cast<int>(p.integer("the number of components", 4));
      if (comps < 1) throw p.error_here("SCALARS needs 1 to 4 components");
      if (lower(p.peek()) == "lookup_table") {
        p.token();
        p.token();
      }
      attribute(name, comps, type);
    } else if (kw == "lookup_table") {
      p.token();
      const std::int64_t n = p.integer("the table size", 1 << 24);
      p.values(static_cast<std::uint64_t>(n) * 4, p.binary() ? "unsigned_char" : "float");
    } else if (kw == "color_scalars") {
      const std::string name = p.token();
      const int comps = static_cast<int>(p.integer("the number of values", 4));
      if (comps < 1) throw p.error_here("COLOR_SCALARS needs 1 to 4 values");
      attribute(name, comps, p.binary() ? "unsigned_char" : "float");
    } else if (kw == "vectors" || kw == "normals") {
      const std::string name = p.token();
      attribute(name, 3, p.token());
    } else if (kw == "tensors" || kw == "tensors6") {
      const std::string name = p.token();
      attribute(name, kw == "tensors" ? 9 : 6, p.token());
    } else if (kw == "texture_coordinates") {
      const std::string name = p.token();
      const int comps = static_cast<int>(p.integer("the dimension", 3));
      attribute(name, std::max(comps, 1), p.token());
    } else if (kw == "global_ids" || kw == "pedigree_ids") {
      const std::string name = p.token();
      attribute(name, 1, p.token());
    } else {
      throw p.error_here("unknown keyword '" + kw + "'");
    }
  }
  build_grid();
  for (DataArray& a : raw_cell_arrays)
    data.cell_arrays.push_back(kind == "unstructured_grid" ? map_cell_array(a, tets.source_cell)
                                                           : std::move(a));
  require_wanted_array(available, options, p.source());
  finish_dataset(data, options, p.source());
  return data;
}

}  // namespace tviv::io
