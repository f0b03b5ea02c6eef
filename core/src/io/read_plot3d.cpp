// PLOT3D reader: a 3D whole grid file (optionally with IBLANK) and an optional Q file or
// function file, one block (a multi-block file holding one block is accepted).
//
// Layout detection: byte order, Fortran record markers, the block-count prefix, float32/float64
// and IBLANK are not stored in the file, so every combination is tried and the one whose
// layout accounts for exactly the file's size (and whose record markers agree) is taken. Sizes
// are computed from the header before anything is allocated, so a lying header is rejected, not
// allocated. A Q or function file that no layout accounts for exactly is still read when its
// header decides it: the grid's byte order, record markers and precision, the grid's dimensions
// in its header, and every record inside the file; the bytes after the last variable are
// ignored with a warning (other writers pad or append; VTK's reader reads such files too).
#include <algorithm>
#include <cstring>
#include <limits>

#include "io_common.hpp"
#include "tviv/core/error.hpp"

namespace tviv::io {
namespace {

struct Layout {
  bool big_endian = true;
  bool markers = false;
  bool multiblock = false;
};

struct Header {
  Layout layout;
  std::vector<std::int64_t> ints;  // the header integers after the block count
  std::size_t data_start = 0;      // first byte after the header records
};

std::int32_t read_i32(const std::string& bytes, std::size_t pos, bool big_endian) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(
      read_uint(reinterpret_cast<const unsigned char*>(bytes.data() + pos), 4, big_endian)));
}

// Reads `count` header ints (after an optional block count) under `layout`; nullopt if the
// layout does not fit (markers disagree, block count not 1, too short).
std::optional<Header> read_header(const std::string& bytes, const Layout& layout, int count,
                                  std::string* block_error) {
  std::size_t pos = 0;
  auto get = [&](std::int32_t& v) {
    if (bytes.size() < pos + 4) return false;
    v = read_i32(bytes, pos, layout.big_endian);
    pos += 4;
    return true;
  };
  std::int32_t marker = 0, v = 0;
  if (layout.multiblock) {
    if (layout.markers && (!get(marker) || marker != 4)) return std::nullopt;
    if (!get(v)) return std::nullopt;
    if (layout.markers && (!get(marker) || marker != 4)) return std::nullopt;
    if (v != 1) {
      if (v > 1 && v < (1 << 20) && block_error)
        *block_error = "a multi-block file with " + std::to_string(v) +
                       " blocks; only single-block files are read";
      return std::nullopt;
    }
  }
  if (layout.markers && (!get(marker) || marker != 4 * count)) return std::nullopt;
  Header h{layout, {}, 0};
  for (int i = 0; i < count; ++i) {
    if (!get(v)) return std::nullopt;
    h.ints.push_back(v);
  }
  if (layout.markers && (!get(marker) || marker != 4 * count)) return std::nullopt;
  h.data_start = pos;
  return h;
}

// Checks one Fortran record of `length` bytes at `pos` (with markers when the layout has them)
// and returns the position of its payload, or nullopt if it does not fit.
std::optional<std::size_t> record(const std::string& bytes, const Layout& layout,
                                  std::size_t& pos, std::uint64_t length) {
  if (!layout.markers) {
    if (length > bytes.size() - std::min(pos, bytes.size())) return std::nullopt;
    const std::size_t start = pos;
    pos += length;
    return start;
  }
  if (pos + 4 > bytes.size() || length > std::numeric_limits<std::int32_t>::max()) return std::nullopt;
  if (static_cast<std::uint64_t>(read_i32(bytes, pos, layout.big_endian)) != length) return std::nullopt;
  if (length + 8 > bytes.size() - pos) return std::nullopt;
  const std::size_t start = pos + 4;
  if (static_cast<std::uint64_t>(read_i32(bytes, start + length, layout.big_endian)) != length)
    return std::nullopt;
  pos = start + length + 4;
  return start;
}

std::vector<Layout> candidate_layouts(const ReadOptions& options) {
  std::vector<Layout> out;
  for (bool big : {true, false}) {
    if (options.plot3d_big_endian && *options.plot3d_big_endian != big) continue;
    for (bool markers : {false, true}) {
      if (options.plot3d_record_markers && *options.plot3d_record_markers != markers) continue;
      for (bool multi : {false, true}) out.push_back(Layout{big, markers, multi});
    }
  }
  return out;
}

bool plausible_dims(const std::vector<std::int64_t>& ints, const std::string& source,
                    std::string* overflow) {
  for (int a = 0; a < 3; ++a)
    if (ints[a] < 1) return false;
  try {
    checked_node_count({ints[0], ints[1], ints[2]}, source);
  } catch (const InputError& e) {
    if (overflow && overflow->empty()) *overflow = e.detail();
    return false;
  }
  return true;
}

std::string first_ints(const std::string& bytes) {
  std::string s;
  for (std::size_t i = 0; i < 4 && 4 * i + 4 <= bytes.size(); ++i)
    s += (i ? ", " : "") + std::to_string(read_i32(bytes, 4 * i, true)) + "/" +
         std::to_string(read_i32(bytes, 4 * i, false));
  return s;
}

struct GridRead {
  CurvilinearGrid grid;
  Layout layout;
  int precision = 4;  // bytes per coordinate
  std::vector<double> iblank;
};

GridRead read_grid_file(const std::filesystem::path& file, const ReadOptions& options) {
  const std::string source = file.string();
  const std::string bytes = read_file(file);
  if (bytes.size() < 12)
    throw InputError(source, at_byte(bytes.size()),
                     "truncated: a PLOT3D grid needs at least its three dimensions (12 bytes)");
  std::string block_error, overflow, size_error;
  for (const Layout& layout : candidate_layouts(options)) {
    const std::optional<Header> h = read_header(bytes, layout, 3, &block_error);
    if (!h || !plausible_dims(h->ints, source, &overflow)) continue;
    const Index3 dims{h->ints[0], h->ints[1], h->ints[2]};
    const auto n = static_cast<std::uint64_t>(dims[0] * dims[1] * dims[2]);
    if (size_error.empty()) {
      const std::uint64_t base = h->data_start + (layout.markers ? 8 : 0);
      size_error = "header dimensions " + std::to_string(dims[0]) + " x " +
                   std::to_string(dims[1]) + " x " + std::to_string(dims[2]) + " (" +
                   (layout.big_endian ? "big" : "little") + "-endian, " +
                   (layout.markers ? "with" : "no") + " record markers) need " +
                   std::to_string(base + 12 * n) + " bytes (float32), " +
                   std::to_string(base + 16 * n) + " (float32 + IBLANK), " +
                   std::to_string(base + 24 * n) + " (float64) or " +
                   std::to_string(base + 28 * n) + " (float64 + IBLANK); the file has " +
                   std::to_string(bytes.size()) +
                   " (truncated, or a solution file without its grid: give GRID+SOLUTION?)";
    }
    for (int precision : {4, 8}) {
      for (bool iblank : {false, true}) {
        std::size_t pos = h->data_start;
        const std::uint64_t length = 3 * n * precision + (iblank ? 4 * n : 0);
        const std::optional<std::size_t> start = record(bytes, layout, pos, length);
        if (!start || pos != bytes.size()) continue;
        GridRead out;
        out.layout = layout;
        out.precision = precision;
        out.grid.dims = dims;
        const ScalarType type = precision == 4 ? ScalarType::Float32 : ScalarType::Float64;
        const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + *start);
        const std::vector<double> xyz = convert_to_double(p, 3 * n, type, layout.big_endian);
        out.grid.points.resize(n);
        for (std::uint64_t i = 0; i < n; ++i)
          out.grid.points[i] = {xyz[i], xyz[n + i], xyz[2 * n + i]};
        if (iblank)
          out.iblank = convert_to_double(p + 3 * n * precision, n, ScalarType::Int32,
                                         layout.big_endian);
        return out;
      }
    }
  }
  if (!size_error.empty()) throw InputError(source, at_byte(0), size_error);
  if (!overflow.empty())
    throw InputError(source, "dimensions", "not a usable PLOT3D grid header: " + overflow);
  if (!block_error.empty()) throw InputError(source, at_byte(0), block_error);
  throw InputError(source, at_byte(0),
                   "not a PLOT3D 3D whole grid: no layout (byte order, record markers, block "
                   "count, float32/64, IBLANK) accounts for the file's " +
                       std::to_string(bytes.size()) +
                       " bytes (truncated, a wrong header, or a solution file without its grid: "
                       "give GRID+SOLUTION); first ints big/little-endian: " +
                       first_ints(bytes));
}

void read_solution(const std::filesystem::path& file, const GridRead& grid,
                   const ReadOptions& options, Dataset& data) {
  const std::string source = file.string();
  const std::string bytes = read_file(file);
  const Index3& dims = grid.grid.dims;
  const auto n = static_cast<std::uint64_t>(dims[0] * dims[1] * dims[2]);
  std::string block_error, overflow, dims_error;
  // The solution is taken to share the grid's byte order and record markers first; the other
  // layouts are still tried (files from different writers).
  std::vector<Layout> layouts = candidate_layouts(options);
  std::stable_partition(layouts.begin(), layouts.end(), [&](const Layout& l) {
    return l.big_endian == grid.layout.big_endian && l.markers == grid.layout.markers;
  });
  auto check_dims = [&](const Header& h) {
    if (h.ints[0] == dims[0] && h.ints[1] == dims[1] && h.ints[2] == dims[2]) return true;
    if (dims_error.empty() && plausible_dims(h.ints, source, &overflow))
      dims_error = "solution dimensions " + std::to_string(h.ints[0]) + " x " +
                   std::to_string(h.ints[1]) + " x " + std::to_string(h.ints[2]) +
                   " differ from the grid's " + std::to_string(dims[0]) + " x " +
                   std::to_string(dims[1]) + " x " + std::to_string(dims[2]);
    return false;
  };
  // exact: the layout accounts for every byte of the file; otherwise the header decides (the
  // grid's layout and precision, every record inside the file) and trailing bytes are ignored.
  auto read_with = [&](const Layout& layout, bool exact) {
    auto accepted = [&](int precision, std::size_t end) {
      if (exact) return end == bytes.size();
      if (precision != grid.precision || end > bytes.size()) return false;
      data.warnings.push_back(source + ": " + std::to_string(bytes.size() - end) +
                              " bytes after the last variable ignored");
      return true;
    };
    // Q file: dims, then (mach, alpha, re, time), then 5 variables.
    if (const auto h = read_header(bytes, layout, 3, &block_error); h && check_dims(*h)) {
      for (int precision : {4, 8}) {
        std::size_t pos = h->data_start;
        const auto head = record(bytes, layout, pos, 4 * precision);
        if (!head) continue;
        const auto body = record(bytes, layout, pos, 5 * n * precision);
        if (!body || !accepted(precision, pos)) continue;
        const ScalarType type = precision == 4 ? ScalarType::Float32 : ScalarType::Float64;
        const auto* base = reinterpret_cast<const unsigned char*>(bytes.data());
        const std::vector<double> params = convert_to_double(base + *head, 4, type, layout.big_endian);
        data.time = params[3];
        data.has_time = true;
        static const char* const names[5] = {"density", "momentum_x", "momentum_y", "momentum_z",
                                              "energy"};
        std::vector<std::pair<std::string, int>> available;
        for (int v = 0; v < 5; ++v) available.emplace_back(names[v], 1);
        available.emplace_back("momentum", 3);
        require_wanted_array(available, options, source);
        for (int v = 0; v < 5; ++v)
          if (wants_array(options, names[v]))
            data.point_arrays.push_back(
                {names[v], 1,
                 convert_to_double(base + *body + v * n * precision, n, type, layout.big_endian)});
        if (wants_array(options, "momentum")) {
          DataArray m{"momentum", 3, std::vector<double>(3 * n)};
          for (int c = 0; c < 3; ++c) {
            const std::vector<double> comp = convert_to_double(
                base + *body + (1 + c) * n * precision, n, type, layout.big_endian);
            for (std::uint64_t i = 0; i < n; ++i) m.values[3 * i + c] = comp[i];
          }
          data.point_arrays.push_back(std::move(m));
        }
        return true;
      }
    }
    // Function file: dims and the number of variables, then the variables.
    if (const auto h = read_header(bytes, layout, 4, &block_error); h && check_dims(*h)) {
      const std::int64_t nvars = h->ints[3];
      if (nvars < 1 || nvars > 4096) return false;
      for (int precision : {4, 8}) {
        std::size_t pos = h->data_start;
        const auto body = record(bytes, layout, pos, static_cast<std::uint64_t>(nvars) * n * precision);
        if (!body || !accepted(precision, pos)) continue;
        const ScalarType type = precision == 4 ? ScalarType::Float32 : ScalarType::Float64;
        const auto* base = reinterpret_cast<const unsigned char*>(bytes.data());
        std::vector<std::pair<std::string, int>> available;
        for (std::int64_t v = 0; v < nvars; ++v) available.emplace_back("function_" + std::to_string(v), 1);
        require_wanted_array(available, options, source);
        for (std::int64_t v = 0; v < nvars; ++v)
          if (wants_array(options, available[v].first))
            data.point_arrays.push_back(
                {available[v].first, 1,
                 convert_to_double(base + *body + v * n * precision, n, type, layout.big_endian)});
        return true;
      }
    }
    return false;
  };
  for (const Layout& layout : layouts)
    if (read_with(layout, true)) return;
  for (const Layout& layout : layouts)
    if (layout.big_endian == grid.layout.big_endian && layout.markers == grid.layout.markers &&
        read_with(layout, false))
      return;
  if (!dims_error.empty()) throw InputError(source, at_byte(0), dims_error);
  if (!block_error.empty()) throw InputError(source, at_byte(0), block_error);
  throw InputError(source, at_byte(0),
                   "not a PLOT3D Q or function file for a " + std::to_string(dims[0]) + " x " +
                       std::to_string(dims[1]) + " x " + std::to_string(dims[2]) +
                       " grid: no layout accounts for the file's " +
                       std::to_string(bytes.size()) + " bytes (truncated, or a wrong header?)");
}

}  // namespace

Dataset read_plot3d(const std::filesystem::path& grid_file, const std::filesystem::path& solution,
                    const ReadOptions& options) {
  GridRead grid = read_grid_file(grid_file, options);
  Dataset data;
  const std::string source =
      solution.empty() ? grid_file.string() : grid_file.string() + "+" + solution.string();
  if (!solution.empty()) {
    read_solution(solution, grid, options, data);
  } else {
    std::vector<std::pair<std::string, int>> available;
    if (!grid.iblank.empty()) available.emplace_back("iblank", 1);
    require_wanted_array(available, options, grid_file.string());
  }
  if (!grid.iblank.empty() && wants_array(options, "iblank"))
    data.point_arrays.push_back({"iblank", 1, std::move(grid.iblank)});
  data.grid = std::move(grid.grid);
  finish_dataset(data, options, source);
  return data;
}

}  // namespace tviv::io
