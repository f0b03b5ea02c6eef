#include "io_common.hpp"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>

#include "tviv/core/error.hpp"

namespace tviv::io {

std::size_t scalar_size(ScalarType type) {
  switch (type) {
    case ScalarType::Int8:
    case ScalarType::UInt8: return 1;
    case ScalarType::Int16:
    case ScalarType::UInt16: return 2;
    case ScalarType::Int32:
    case ScalarType::UInt32:
    case ScalarType::Float32: return 4;
    case ScalarType::Int64:
    case ScalarType::UInt64:
    case ScalarType::Float64: return 8;
  }
  return 0;
}

std::string vtk_type_name(ScalarType type) {
  static const char* const names[] = {"Int8",  "UInt8",  "Int16", "UInt16",  "Int32",
                                      "UInt32", "Int64", "UInt64", "Float32", "Float64"};
  return names[static_cast<int>(type)];
}

std::optional<ScalarType> scalar_type_from_vtk_name(std::string_view name) {
  for (int t = 0; t <= static_cast<int>(ScalarType::Float64); ++t)
    if (vtk_type_name(static_cast<ScalarType>(t)) == name) return static_cast<ScalarType>(t);
  // Names of VTK XML files written before version 0.1 typing was settled.
  if (name == "Char") return ScalarType::Int8;
  if (name == "UnsignedChar") return ScalarType::UInt8;
  return std::nullopt;
}

std::optional<ScalarType> scalar_type_from_plain_name(std::string_view name) {
  const std::string n = lower(name);
  static const std::pair<const char*, ScalarType> names[] = {
      {"int8", ScalarType::Int8},       {"uint8", ScalarType::UInt8},
      {"int16", ScalarType::Int16},     {"uint16", ScalarType::UInt16},
      {"int32", ScalarType::Int32},     {"uint32", ScalarType::UInt32},
      {"int64", ScalarType::Int64},     {"uint64", ScalarType::UInt64},
      {"float32", ScalarType::Float32}, {"float64", ScalarType::Float64},
      {"float", ScalarType::Float32},   {"double", ScalarType::Float64}};
  for (const auto& [key, type] : names)
    if (n == key) return type;
  return std::nullopt;
}

namespace {
template <class T>
void convert_typed(const unsigned char* src, std::size_t count, bool swap, double* dst) {
  using U = std::conditional_t<sizeof(T) == 1, std::uint8_t,
            std::conditional_t<sizeof(T) == 2, std::uint16_t,
            std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
  for (std::size_t i = 0; i < count; ++i) {
    U bits;
    std::memcpy(&bits, src + i * sizeof(T), sizeof(T));
    if (swap) {
      if constexpr (sizeof(T) == 2) bits = __builtin_bswap16(bits);
      if constexpr (sizeof(T) == 4) bits = __builtin_bswap32(bits);
      if constexpr (sizeof(T) == 8) bits = __builtin_bswap64(bits);
    }
    T value;
    std::memcpy(&value, &bits, sizeof(T));
    dst[i] = static_cast<double>(value);
  }
}
}  // namespace

void convert_to_double(const unsigned char* src, std::size_t count, ScalarType type,
                       bool big_endian, double* dst) {
  const bool swap = big_endian != (std::endian::native == std::endian::big);
  switch (type) {
    case ScalarType::Int8: return convert_typed<std::int8_t>(src, count, swap, dst);
    case ScalarType::UInt8: return convert_typed<std::uint8_t>(src, count, swap, dst);
    case ScalarType::Int16: return convert_typed<std::int16_t>(src, count, swap, dst);
    case ScalarType::UInt16: return convert_typed<std::uint16_t>(src, count, swap, dst);
    case ScalarType::Int32: return convert_typed<std::int32_t>(src, count, swap, dst);
    case ScalarType::UInt32: return convert_typed<std::uint32_t>(src, count, swap, dst);
    case ScalarType::Int64: return convert_typed<std::int64_t>(src, count, swap, dst);
    case ScalarType::UInt64: return convert_typed<std::uint64_t>(src, count, swap, dst);
    case ScalarType::Float32: return convert_typed<float>(src, count, swap, dst);
    case ScalarType::Float64: return convert_typed<double>(src, count, swap, dst);
  }
}

std::vector<double> convert_to_double(const unsigned char* src, std::size_t count,
                                      ScalarType type, bool big_endian) {
  std::vector<double> out(count);
  convert_to_double(src, count, type, big_endian, out.data());
  return out;
}

std::uint64_t read_uint(const unsigned char* src, int bytes, bool big_endian) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) {
    const int shift = 8 * (big_endian ? bytes - 1 - i : i);
    v |= std::uint64_t{src[i]} << shift;
  }
  return v;
}

std::string read_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw InputError(file.string(), "", "file not found");
  if (std::filesystem::is_directory(file, ec))
    throw InputError(file.string(), "", "is a folder, expected a file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open for reading");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  std::string bytes(static_cast<std::size_t>(std::max<std::streamoff>(size, 0)), '\0');
  if (size > 0) in.read(bytes.data(), size);
  if (!in) throw InputError(file.string(), "", "read failed");
  return bytes;
}

namespace {
int base64_value(unsigned char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}
bool is_space(unsigned char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }
}  // namespace

std::string decode_base64(std::string_view text, std::size_t pos, std::size_t max_bytes,
                          const std::string& source, std::size_t* end) {
  std::string out;
  out.reserve(std::min(max_bytes, text.size() * 3 / 4 + 3));
  char group[4];
  std::size_t group_start = pos;
  while (out.size() < max_bytes) {
    int filled = 0;
    while (filled < 4 && pos < text.size() && text[pos] != '<') {
      const unsigned char c = static_cast<unsigned char>(text[pos]);
      if (is_space(c)) {
        ++pos;
        continue;
      }
      if (filled == 0) group_start = pos;
      if (c != '=' && base64_value(c) < 0)
        throw InputError(source, at_byte(pos),
                         std::string("expected base64 data, found character '") +
                             static_cast<char>(c) + "'");
      group[filled++] = static_cast<char>(c);
      ++pos;
    }
    if (filled == 0) break;
    if (filled < 4)
      throw InputError(source, at_byte(group_start), "base64 data ends inside a 4-character group");
    const int a = base64_value(group[0]), b = base64_value(group[1]);
    if (a < 0 || b < 0) throw InputError(source, at_byte(group_start), "misplaced base64 padding");
    const std::uint32_t c2 = group[2] == '=' ? 0 : base64_value(group[2]);
    const std::uint32_t c3 = group[3] == '=' ? 0 : base64_value(group[3]);
    const std::uint32_t triple = (std::uint32_t(a) << 18) | (std::uint32_t(b) << 12) | (c2 << 6) | c3;
    out.push_back(static_cast<char>((triple >> 16) & 0xff));
    if (group[2] != '=') out.push_back(static_cast<char>((triple >> 8) & 0xff));
    if (group[2] != '=' && group[3] != '=') out.push_back(static_cast<char>(triple & 0xff));
  }
  if (end) *end = pos;
  return out;
}

std::string encode_base64(std::string_view bytes) {
  static const char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t t = (std::uint32_t(std::uint8_t(bytes[i])) << 16) |
                            (std::uint32_t(std::uint8_t(bytes[i + 1])) << 8) |
                            std::uint32_t(std::uint8_t(bytes[i + 2]));
    out += alphabet[(t >> 18) & 63];
    out += alphabet[(t >> 12) & 63];
    out += alphabet[(t >> 6) & 63];
    out += alphabet[t & 63];
  }
  if (i < bytes.size()) {
    std::uint32_t t = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) t |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    out += alphabet[(t >> 18) & 63];
    out += alphabet[(t >> 12) & 63];
    out += i + 1 < bytes.size() ? alphabet[(t >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

void inflate_into(const unsigned char* src, std::size_t size, char* dst, std::size_t expected,
                  bool gzip, const std::string& source, const std::string& where) {
  z_stream zs{};
  if (inflateInit2(&zs, gzip ? 15 + 32 : 15) != Z_OK)
    throw InputError(source, where, "cannot initialise zlib");
  std::size_t consumed = 0, produced = 0;
  const std::size_t chunk = std::size_t{1} << 30;  // zlib counts in 32-bit uInt
  unsigned char spare = 0;  // once dst is full: room for one byte, to notice surplus data
  auto fail = [&](const std::string& what) {
    inflateEnd(&zs);
    throw InputError(source, where, what);
  };
  while (true) {
    const bool full = produced == expected;
    zs.next_in = const_cast<Bytef*>(src + consumed);
    zs.avail_in = static_cast<uInt>(std::min(size - consumed, chunk));
    zs.next_out = full ? &spare : reinterpret_cast<Bytef*>(dst + produced);
    zs.avail_out = full ? 1u : static_cast<uInt>(std::min(expected - produced, chunk));
    const uInt in_before = zs.avail_in, out_before = zs.avail_out;
    const int rc = inflate(&zs, Z_NO_FLUSH);
    consumed += in_before - zs.avail_in;
    const std::size_t made = out_before - zs.avail_out;
    if (full && made > 0)
      fail("compressed data holds more than the " + std::to_string(expected) + " bytes expected");
    if (!full) produced += made;
    if (rc == Z_STREAM_END) break;
    if (rc != Z_OK && rc != Z_BUF_ERROR)
      fail(std::string("corrupt compressed data (zlib: ") + (zs.msg ? zs.msg : "error") + ")");
    if (in_before == zs.avail_in && made == 0)
      fail("compressed data ends early: " + std::to_string(produced) + " of " +
           std::to_string(expected) + " bytes");
  }
  inflateEnd(&zs);
  if (produced != expected)
    throw InputError(source, where,
                     "compressed data gives " + std::to_string(produced) + " bytes, expected " +
                         std::to_string(expected));
}

std::string inflate_exact(const unsigned char* src, std::size_t size, std::size_t expected,
                          bool gzip, const std::string& source, const std::string& where) {
  std::string out(expected, '\0');
  inflate_into(src, size, out.data(), expected, gzip, source, where);
  return out;
}

void require_wanted_array(const std::vector<std::pair<std::string, int>>& available,
                          const ReadOptions& options, const std::string& source) {
  if (options.array.empty()) return;
  const std::string base = wanted_base_name(options);
  std::string list;
  for (const auto& [name, components] : available) {
    if (name == base) return;
    list += (list.empty() ? "'" : ", '") + name + "'(" + std::to_string(components) + ")";
  }
  throw InputError(source, "array '" + base + "'",
                   "no point array of that name; available: " + (list.empty() ? "none" : list));
}

bool parse_double(std::string_view token, double& out) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, out);
  if (ec == std::errc::result_out_of_range) {
    // Denormal or huge literal: strtod gives the nearest value (0 or inf) as other readers do.
    out = std::strtod(std::string(token).c_str(), nullptr);
    return true;
  }
  if (ec != std::errc() || ptr != last) {
    const std::string t = lower(token);
    if (t == "nan" || t == "-nan" || t == "1.#qnan" || t == "-1.#ind") {
      out = std::nan("");
      return true;
    }
    if (t == "inf" || t == "infinity" || t == "1.#inf") {
      out = HUGE_VAL;
      return true;
    }
    if (t == "-inf" || t == "-infinity" || t == "-1.#inf") {
      out = -HUGE_VAL;
      return true;
    }
    return false;
  }
  return true;
}

std::vector<double> parse_numbers(std::string_view text, std::size_t count,
                                  const std::string& source, const std::string& where) {
  const bool any_count = count == static_cast<std::size_t>(-1);
  std::vector<double> out;
  out.reserve(std::min<std::size_t>(count, text.size() / 2 + 1));
  std::size_t pos = 0;
  while (pos < text.size()) {
    while (pos < text.size() && is_space(static_cast<unsigned char>(text[pos]))) ++pos;
    if (pos >= text.size()) break;
    std::size_t end = pos;
    while (end < text.size() && !is_space(static_cast<unsigned char>(text[end]))) ++end;
    if (out.size() == count)
      throw InputError(source, where,
                       "more than the " + std::to_string(count) + " values expected");
    double v;
    if (!parse_double(text.substr(pos, end - pos), v))
      throw InputError(source, where,
                       "value " + std::to_string(out.size()) + ": expected a number, found '" +
                           std::string(text.substr(pos, std::min<std::size_t>(end - pos, 40))) +
                           "'");
    out.push_back(v);
    pos = end;
  }
  if (!any_count && out.size() != count)
    throw InputError(source, where,
                     "expected " + std::to_string(count) + " values, found " +
                         std::to_string(out.size()));
  return out;
}

namespace {
double signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
         u[2] * (v[0] * w[1] - v[1] * w[0]);
}

const char* vtk_cell_name(std::int64_t type) {
  switch (type) {
    case 1: return "VTK_VERTEX";
    case 2: return "VTK_POLY_VERTEX";
    case 3: return "VTK_LINE";
    case 4: return "VTK_POLY_LINE";
    case 5: return "VTK_TRIANGLE";
    case 6: return "VTK_TRIANGLE_STRIP";
    case 7: return "VTK_POLYGON";
    case 8: return "VTK_PIXEL";
    case 9: return "VTK_QUAD";
    case 10: return "VTK_TETRA";
    case 11: return "VTK_VOXEL";
    case 12: return "VTK_HEXAHEDRON";
    case 13: return "VTK_WEDGE";
    case 14: return "VTK_PYRAMID";
    case 15: return "VTK_PENTAGONAL_PRISM";
    case 16: return "VTK_HEXAGONAL_PRISM";
    case 21: return "VTK_QUADRATIC_EDGE";
    case 22: return "VTK_QUADRATIC_TRIANGLE";
    case 23: return "VTK_QUADRATIC_QUAD";
    case 24: return "VTK_QUADRATIC_TETRA";
    case 25: return "VTK_QUADRATIC_HEXAHEDRON";
    case 26: return "VTK_QUADRATIC_WEDGE";
    case 27: return "VTK_QUADRATIC_PYRAMID";
    case 42: return "VTK_POLYHEDRON";
    default: return "unknown";
  }
}

// Cell types whose dimension is below 3 (points, lines, surfaces, linear or higher order).
bool is_lower_dimensional(std::int64_t type) {
  return (type >= 1 && type <= 9) || type == 21 || type == 22 || type == 23 || type == 28 ||
         type == 30 || type == 34 || type == 35 || type == 36 || type == 37 || type == 68 ||
         type == 69 || type == 70 || type == 75 || type == 76 || type == 77;
}
}  // namespace

CellsToTets cells_to_tets(const std::vector<std::int64_t>& types,
                          const std::vector<std::int64_t>& connectivity,
                          const std::vector<std::int64_t>& offsets,
                          const std::vector<Vec3>& points, const std::string& source) {
  CellsToTets out;
  const auto n_points = static_cast<std::int64_t>(points.size());
  std::int64_t skipped = 0, quadratic = 0, split_other = 0;
  std::vector<std::int64_t> skipped_types;
  out.tets.reserve(types.size());
  for (std::size_t c = 0; c < types.size(); ++c) {
    const std::int64_t begin = offsets[c], end = offsets[c + 1];
    if (begin < 0 || end < begin || end > static_cast<std::int64_t>(connectivity.size()))
      throw InputError(source, "cell " + std::to_string(c),
                       "connectivity range [" + std::to_string(begin) + ", " +
                           std::to_string(end) + ") outside the " +
                           std::to_string(connectivity.size()) + " connectivity entries");
    const std::int64_t t = types[c];
    if (is_lower_dimensional(t)) {
      ++skipped;
      if (std::find(skipped_types.begin(), skipped_types.end(), t) == skipped_types.end())
        skipped_types.push_back(t);
      continue;
    }
    const std::int64_t expected = t == 10 ? 4 : t == 24 ? 10 : t == 13 ? 6 : t == 14 ? 5 : -1;
    if (expected < 0)
      throw InputError(source, "cell " + std::to_string(c),
                       "cell type " + std::to_string(t) + " (" + vtk_cell_name(t) +
                           ") is not supported; only tetrahedra (10), quadratic tetrahedra "
                           "(24), wedges (13) and pyramids (14) are read");
    if (end - begin != expected)
      throw InputError(source, "cell " + std::to_string(c),
                       std::string(vtk_cell_name(t)) + " needs " + std::to_string(expected) +
                           " points, the cell has " + std::to_string(end - begin));
    const std::int64_t* v = connectivity.data() + begin;
    for (std::int64_t i = 0; i < expected; ++i)
      if (v[i] < 0 || v[i] >= n_points)
        throw InputError(source, "cell " + std::to_string(c),
                         "point index " + std::to_string(v[i]) + " out of range [0, " +
                             std::to_string(n_points) + ")");
    if (t == 10) {
      out.tets.push_back({v[0], v[1], v[2], v[3]});
      out.source_cell.push_back(static_cast<std::int64_t>(c));
      continue;
    }
    if (t == 13 || t == 14) {
      // Wedges and pyramids: every quadrilateral face is split along the diagonal through its
      // smallest global point id, so neighbouring cells split a shared face the same way
      // (Dompierre et al. 1999); pieces are oriented positively.
      ++split_other;
      auto push = [&](std::int64_t a, std::int64_t b, std::int64_t d, std::int64_t e) {
        std::array<std::int64_t, 4> tet{a, b, d, e};
        if (signed_volume(points[a], points[b], points[d], points[e]) < 0) std::swap(tet[2], tet[3]);
        out.tets.push_back(tet);
        out.source_cell.push_back(static_cast<std::int64_t>(c));
      };
      if (t == 14) {  // base 0-1-2-3, apex 4
        if (std::min(v[0], v[2]) < std::min(v[1], v[3])) {
          push(v[0], v[1], v[2], v[4]);
          push(v[0], v[2], v[3], v[4]);
        } else {
          push(v[1], v[2], v[3], v[4]);
          push(v[1], v[3], v[0], v[4]);
        }
        continue;
      }
      // Wedge: triangles 0-1-2 and 3-4-5, edges 0-3, 1-4, 2-5. Relabel so that the smallest id
      // is w[0]; its two quads then split through w[0], the third by its own smallest id.
      const int m = static_cast<int>(std::min_element(v, v + 6) - v);
      const int r = m % 3;
      const int lo = m < 3 ? 0 : 3, hi = m < 3 ? 3 : 0;
      const std::int64_t w[6] = {v[lo + r],      v[lo + (r + 1) % 3], v[lo + (r + 2) % 3],
                                 v[hi + r],      v[hi + (r + 1) % 3], v[hi + (r + 2) % 3]};
      if (std::min(w[1], w[5]) < std::min(w[2], w[4])) {
        push(w[0], w[1], w[2], w[5]);
        push(w[0], w[1], w[5], w[4]);
        push(w[0], w[4], w[5], w[3]);
      } else {
        push(w[0], w[1], w[2], w[4]);
        push(w[0], w[4], w[2], w[5]);
        push(w[0], w[4], w[5], w[3]);
      }
      continue;
    }
    // Quadratic tetrahedron: corners 0-3, mid-edge nodes 4:(0,1) 5:(1,2) 6:(2,0) 7:(0,3)
    // 8:(1,3) 9:(2,3). Four corner tetrahedra plus the inner octahedron split around the
    // diagonal 4-9; each piece is reoriented to the parent's orientation.
    ++quadratic;
    static const int pieces[8][4] = {{0, 4, 6, 7}, {4, 1, 5, 8}, {6, 5, 2, 9}, {7, 8, 9, 3},
                                     {4, 9, 5, 8}, {4, 9, 8, 7}, {4, 9, 7, 6}, {4, 9, 6, 5}};
    const double parent = signed_volume(points[v[0]], points[v[1]], points[v[2]], points[v[3]]);
    for (const auto& p : pieces) {
      std::array<std::int64_t, 4> tet{v[p[0]], v[p[1]], v[p[2]], v[p[3]]};
      const double vol =
          signed_volume(points[tet[0]], points[tet[1]], points[tet[2]], points[tet[3]]);
      if ((vol < 0) != (parent < 0)) std::swap(tet[2], tet[3]);
      out.tets.push_back(tet);
      out.source_cell.push_back(static_cast<std::int64_t>(c));
    }
  }
  if (skipped > 0) {
    std::string names;
    for (std::int64_t t : skipped_types)
      names += (names.empty() ? "" : ", ") + std::string(vtk_cell_name(t));
    out.warnings.push_back("skipped " + std::to_string(skipped) +
                           " cells of dimension below 3 (" + names + ")");
  }
  if (quadratic > 0)
    out.warnings.push_back("split " + std::to_string(quadratic) +
                           " quadratic tetrahedra into 8 linear tetrahedra each");
  if (split_other > 0)
    out.warnings.push_back("split " + std::to_string(split_other) +
                           " wedges/pyramids into tetrahedra (3 and 2 each)");
  return out;
}

DataArray map_cell_array(const DataArray& array, const std::vector<std::int64_t>& source_cell) {
  DataArray out{array.name, array.components, {}};
  out.values.reserve(source_cell.size() * array.components);
  for (std::int64_t c : source_cell)
    for (int k = 0; k < array.components; ++k)
      out.values.push_back(array.values[static_cast<std::size_t>(c) * array.components + k]);
  return out;
}

void finish_dataset(Dataset& data, const ReadOptions& options, const std::string& source) {
  check_grid(data.grid, source);
  const auto nodes = static_cast<std::size_t>(node_count(data.grid));
  const auto cells = static_cast<std::size_t>(cell_count(data.grid));
  for (const auto* arrays : {&data.point_arrays, &data.cell_arrays}) {
    const std::size_t n = arrays == &data.point_arrays ? nodes : cells;
    for (const DataArray& a : *arrays) {
      if (a.components < 1 || a.values.size() != n * static_cast<std::size_t>(a.components))
        throw InputError(source, "array '" + a.name + "'",
                         "has " + std::to_string(a.values.size()) + " values, expected " +
                             std::to_string(n) + " " +
                             (arrays == &data.point_arrays ? "points" : "cells") + " x " +
                             std::to_string(a.components) + " components");
      if (!options.allow_nonfinite) check_finite(a.values, source, a.name);
    }
  }
  if (!options.array.empty() && !options.grid_only) select_scalar(data, options.array, source);
}

std::string wanted_base_name(const ReadOptions& options) {
  const std::string& name = options.array;
  if (const auto colon = name.rfind(':'); colon != std::string::npos && colon + 1 < name.size() &&
                                          name.find_first_not_of("0123456789", colon + 1) ==
                                              std::string::npos)
    return name.substr(0, colon);
  return name;
}

bool wants_array(const ReadOptions& options, const std::string& name) {
  if (options.grid_only) return false;
  return options.array.empty() || wanted_base_name(options) == name;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && is_space(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && is_space(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

}  // namespace tviv::io
