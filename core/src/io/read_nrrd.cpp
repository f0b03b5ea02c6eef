// NRRD reader (.nrrd with attached data, .nhdr with a detached data file): raw, gzip and ascii
// encodings, either byte order, 1 to 3 space axes (padded to 3D with size 1), plus an optional
// leading non-space axis read as components. Spacing comes from "spacings" or an axis-aligned
// "space directions"; the origin from "space origin" (or "axis mins").
#include <cmath>
#include <sstream>

#include "io_common.hpp"
#include "tviv/core/error.hpp"

namespace tviv::io {
namespace {

std::optional<ScalarType> nrrd_type(const std::string& t0) {
  std::string t = lower(t0);
  static const std::pair<const char*, ScalarType> names[] = {
      {"signed char", ScalarType::Int8},  {"int8", ScalarType::Int8},
      {"int8_t", ScalarType::Int8},       {"uchar", ScalarType::UInt8},
      {"unsigned char", ScalarType::UInt8}, {"uint8", ScalarType::UInt8},
      {"uint8_t", ScalarType::UInt8},     {"short", ScalarType::Int16},
      {"short int", ScalarType::Int16},   {"signed short", ScalarType::Int16},
      {"signed short int", ScalarType::Int16}, {"int16", ScalarType::Int16},
      {"int16_t", ScalarType::Int16},     {"ushort", ScalarType::UInt16},
      {"unsigned short", ScalarType::UInt16}, {"unsigned short int", ScalarType::UInt16},
      {"uint16", ScalarType::UInt16},     {"uint16_t", ScalarType::UInt16},
      {"int", ScalarType::Int32},         {"signed int", ScalarType::Int32},
      {"int32", ScalarType::Int32},       {"int32_t", ScalarType::Int32},
      {"uint", ScalarType::UInt32},       {"unsigned int", ScalarType::UInt32},
      {"uint32", ScalarType::UInt32},     {"uint32_t", ScalarType::UInt32},
      {"longlong", ScalarType::Int64},    {"long long", ScalarType::Int64},
      {"long long int", ScalarType::Int64}, {"signed long long", ScalarType::Int64},
      {"signed long long int", ScalarType::Int64}, {"int64", ScalarType::Int64},
      {"int64_t", ScalarType::Int64},     {"ulonglong", ScalarType::UInt64},
      {"unsigned long long", ScalarType::UInt64}, {"unsigned long long int", ScalarType::UInt64},
      {"uint64", ScalarType::UInt64},     {"uint64_t", ScalarType::UInt64},
      {"float", ScalarType::Float32},     {"double", ScalarType::Float64}};
  for (const auto& [key, type] : names)
    if (t == key) return type;
  return std::nullopt;
}

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// "(1,0,0) (0,2,0) none" -> vectors (empty for "none").
std::vector<std::vector<double>> parse_directions(const std::string& s, const std::string& source,
                                                  const std::string& where) {
  std::vector<std::vector<double>> out;
  std::size_t pos = 0;
  while (true) {
    while (pos < s.size() && std::isspace(static_cast<unsigned char>(s[pos]))) ++pos;
    if (pos >= s.size()) break;
    if (s.compare(pos, 4, "none") == 0) {
      out.emplace_back();
      pos += 4;
      continue;
    }
    if (s[pos] != '(') throw InputError(source, where, "expected '(x,y,z)' or none");
    const std::size_t close = s.find(')', pos);
    if (close == std::string::npos) throw InputError(source, where, "missing ')'");
    std::string inner = s.substr(pos + 1, close - pos - 1);
    for (char& c : inner)
      if (c == ',') c = ' ';
    std::vector<double> v;
    for (const std::string& w : words(inner)) {
      double x;
      if (!parse_double(w, x)) throw InputError(source, where, "expected a number, found '" + w + "'");
      v.push_back(x);
    }
    out.push_back(std::move(v));
    pos = close + 1;
  }
  return out;
}

}  // namespace

Dataset read_nrrd(const std::filesystem::path& file, const ReadOptions& options) {
  const std::string source = file.string();
  const std::string bytes = read_file(file);
  if (bytes.compare(0, 4, "NRRD") != 0)
    throw InputError(source, at_line(1), "expected the magic 'NRRD000X' (not a NRRD file)");
  std::size_t pos = 0;
  std::uint64_t line_no = 0;
  std::vector<std::pair<std::string, std::string>> fields;
  std::vector<std::uint64_t> field_lines;
  bool header_ended = false;
  while (pos < bytes.size()) {
    const std::size_t eol = bytes.find('\n', pos);
    std::string l = bytes.substr(pos, eol == std::string::npos ? std::string::npos : eol - pos);
    pos = eol == std::string::npos ? bytes.size() : eol + 1;
    ++line_no;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    if (line_no == 1) continue;  // magic
    if (l.empty()) {
      header_ended = true;
      break;
    }
    if (l[0] == '#') continue;
    if (l.find(":=") != std::string::npos && l.find(":=") < l.find(": ")) continue;  // key/value
    const std::size_t colon = l.find(": ");
    if (colon == std::string::npos)
      throw InputError(source, at_line(line_no), "expected 'field: value', found '" + l + "'");
    fields.emplace_back(lower(trim(l.substr(0, colon))), trim(l.substr(colon + 2)));
    field_lines.push_back(line_no);
  }
  auto field = [&](std::initializer_list<const char*> names) -> std::optional<std::pair<std::string, std::uint64_t>> {
    for (std::size_t i = 0; i < fields.size(); ++i)
      for (const char* n : names)
        if (fields[i].first == n) return std::make_pair(fields[i].second, field_lines[i]);
    return std::nullopt;
  };
  auto required = [&](const char* name) {
    auto f = field({name});
    if (!f) throw InputError(source, "header", std::string("missing required field '") + name + "'");
    return *f;
  };

  const auto [type_name, type_line] = required("type");
  const std::optional<ScalarType> type = nrrd_type(type_name);
  if (!type)
    throw InputError(source, at_line(type_line), "unsupported type '" + type_name + "'");
  const auto [dim_text, dim_line] = required("dimension");
  double dim_d;
  if (!parse_double(dim_text, dim_d) || !(dim_d >= 1 && dim_d <= 4) ||  // NaN fails here, before the cast
      dim_d != static_cast<int>(dim_d))
    throw InputError(source, at_line(dim_line), "dimension must be 1 to 4, got '" + dim_text + "'");
  const int dimension = static_cast<int>(dim_d);
  const auto [sizes_text, sizes_line] = required("sizes");
  const std::vector<std::string> size_words = words(sizes_text);
  if (static_cast<int>(size_words.size()) != dimension)
    throw InputError(source, at_line(sizes_line),
                     "expected " + std::to_string(dimension) + " sizes, got " +
                         std::to_string(size_words.size()));
  std::vector<std::int64_t> sizes;
  for (const std::string& w : size_words) {
    double v;
    // Range first (NaN fails it): converting an out-of-range double to int64 is undefined.
    if (!parse_double(w, v) || !(v >= 1 && v <= 9e15) || v != std::floor(v))
      throw InputError(source, at_line(sizes_line), "sizes must be positive integers, got '" + w + "'");
    sizes.push_back(static_cast<std::int64_t>(v));
  }
  // A 4D nrrd: the first axis holds components (a vector or tensor per node).
  int components = 1;
  std::size_t first_space = 0;
  if (dimension == 4) {
    if (sizes[0] > 64)
      throw InputError(source, at_line(sizes_line),
                       "a 4D nrrd is read as components x 3D; the first size must be at most 64");
    components = static_cast<int>(sizes[0]);
    first_space = 1;
  }
  Index3 dims{1, 1, 1};
  for (std::size_t a = first_space; a < sizes.size(); ++a) dims[a - first_space] = sizes[a];
  const std::int64_t nodes = checked_node_count(dims, source);

  RegularGrid grid{dims, {0, 0, 0}, {1, 1, 1}};
  if (auto f = field({"spacings"})) {
    const std::vector<std::string> w = words(f->first);
    for (std::size_t a = first_space; a < w.size() && a - first_space < 3; ++a) {
      double v;
      if (lower(w[a]) == "nan") continue;
      if (!parse_double(w[a], v))
        throw InputError(source, at_line(f->second), "expected a spacing, found '" + w[a] + "'");
      grid.spacing[a - first_space] = v;
    }
  }
  if (auto f = field({"axis mins", "axismins"})) {
    const std::vector<std::string> w = words(f->first);
    for (std::size_t a = first_space; a < w.size() && a - first_space < 3; ++a) {
      double v;
      if (parse_double(w[a], v) && std::isfinite(v)) grid.origin[a - first_space] = v;
    }
  }
  if (auto f = field({"space directions"})) {
    const auto dirs = parse_directions(f->first, source, at_line(f->second));
    std::size_t space_axis = 0;
    for (const auto& d : dirs) {
      if (d.empty()) continue;  // "none": the component axis
      if (space_axis >= 3 || d.size() != 3)
        throw InputError(source, at_line(f->second), "expected 3D space direction vectors");
      for (int c = 0; c < 3; ++c)
        if (c != static_cast<int>(space_axis) && d[c] != 0)
          throw InputError(source, at_line(f->second),
                           "only axis-aligned space directions are read (a regular grid)");
      grid.spacing[space_axis] = d[space_axis];
      ++space_axis;
    }
  }
  if (auto f = field({"space origin"})) {
    const auto o = parse_directions(f->first, source, at_line(f->second));
    if (o.size() != 1 || o[0].size() < 1 || o[0].size() > 3)
      throw InputError(source, at_line(f->second), "expected '(x,y,z)'");
    for (std::size_t a = 0; a < o[0].size(); ++a) grid.origin[a] = o[0][a];
  }

  const std::string encoding = lower(field({"encoding"}) ? field({"encoding"})->first : "raw");
  const std::size_t value_size = scalar_size(*type);
  bool big_endian = false;
  if (auto f = field({"endian"})) {
    const std::string e = lower(f->first);
    if (e != "big" && e != "little")
      throw InputError(source, at_line(f->second), "endian must be big or little");
    big_endian = e == "big";
  } else if (value_size > 1 && (encoding == "raw" || encoding == "gzip" || encoding == "gz")) {
    throw InputError(source, "header", "missing required field 'endian' for multi-byte raw data");
  }

  // The data: attached after the blank line, or in the detached file.
  std::string detached_bytes;
  std::string data_source = source;
  std::string_view data_view;
  if (auto f = field({"data file", "datafile"})) {
    const std::vector<std::string> w = words(f->first);
    if (w.empty() || w[0] == "LIST" || w.size() > 1)
      throw InputError(source, at_line(f->second),
                       "only a single detached data file is read (no LIST or file patterns)");
    std::filesystem::path data_file = w[0];
    if (data_file.is_relative()) data_file = file.parent_path() / data_file;
    data_source = data_file.string();
    detached_bytes = read_file(data_file);
    data_view = detached_bytes;
  } else {
    if (!header_ended)
      throw InputError(source, at_line(line_no),
                       "truncated: the header does not end with a blank line before the data");
    data_view = std::string_view(bytes).substr(pos);
  }
  std::int64_t line_skip = 0, byte_skip = 0;
  auto integer_field = [&](std::initializer_list<const char*> names, std::int64_t& out) {
    auto f = field(names);
    if (!f) return;
    double v;
    if (!parse_double(f->first, v) || !(v >= -1 && v <= 9e15) || v != std::floor(v))
      throw InputError(source, at_line(f->second), "expected an integer, found '" + f->first + "'");
    out = static_cast<std::int64_t>(v);
  };
  integer_field({"line skip", "lineskip"}, line_skip);
  integer_field({"byte skip", "byteskip"}, byte_skip);
  for (std::int64_t i = 0; i < line_skip; ++i) {
    const std::size_t eol = data_view.find('\n');
    if (eol == std::string_view::npos)
      throw InputError(data_source, "", "truncated: fewer lines than 'line skip'");
    data_view.remove_prefix(eol + 1);
  }

  const std::uint64_t count = static_cast<std::uint64_t>(nodes) * components;
  const std::uint64_t need = count * value_size;
  std::string inflated;
  std::vector<double> values;
  if (encoding == "raw" || encoding == "gzip" || encoding == "gz") {
    if (encoding == "raw") {
      if (byte_skip == -1) {  // the data are the last bytes of the file
        if (data_view.size() < need)
          throw InputError(data_source, "", "truncated: fewer than the " + std::to_string(need) + " data bytes");
        data_view.remove_prefix(data_view.size() - need);
      } else if (byte_skip > 0) {
        if (static_cast<std::uint64_t>(byte_skip) > data_view.size())
          throw InputError(data_source, "", "truncated: fewer bytes than 'byte skip'");
        data_view.remove_prefix(static_cast<std::size_t>(byte_skip));
      }
      if (data_view.size() < need)
        throw InputError(data_source, at_byte(bytes.size() - (detached_bytes.empty() ? data_view.size() : 0)),
                         "truncated: " + std::to_string(count) + " " + type_name + " values need " +
                             std::to_string(need) + " bytes, " + std::to_string(data_view.size()) +
                             " remain");
    } else {
      // gzip can expand data at most about 1032:1; a larger claim is a lying header.
      if (need / 1100 > data_view.size() + 64)
        throw InputError(data_source, "", "sizes claim far more data than the gzip stream can hold");
      inflated = inflate_exact(reinterpret_cast<const unsigned char*>(data_view.data()),
                               data_view.size(), need, true, data_source, "gzip data");
      if (byte_skip > 0) throw InputError(source, "byte skip", "byte skip with gzip is not supported");
      data_view = inflated;
    }
    values = convert_to_double(reinterpret_cast<const unsigned char*>(data_view.data()), count,
                               *type, big_endian);
  } else if (encoding == "ascii" || encoding == "text" || encoding == "txt") {
    values = parse_numbers(data_view, count, data_source, "ascii data");
  } else {
    throw InputError(source, "encoding",
                     "unsupported encoding '" + encoding + "'; expected raw, gzip or ascii");
  }

  Dataset data;
  data.grid = grid;
  std::string name = "values";  // NRRD has no array name; "content" is a description
  require_wanted_array({{name, components}}, options, source);
  if (wants_array(options, name)) data.point_arrays.push_back({name, components, std::move(values)});
  finish_dataset(data, options, source);
  return data;
}

}  // namespace tviv::io
