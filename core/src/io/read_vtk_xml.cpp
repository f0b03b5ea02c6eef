// VTK XML reader: ImageData (.vti), StructuredGrid (.vts), UnstructuredGrid (.vtu).
//
// Data arrays may be ascii, inline base64 ("binary") or appended (raw or base64), optionally
// compressed with vtkZLibDataCompressor: a header of header_type integers
// [nblocks, blocksize, lastblocksize, csize_0 .. csize_{n-1}] followed by the zlib blocks.
// Uncompressed binary arrays have a one-integer header (the byte count). Raw appended data is not
// XML, so the file is split at the '_' that starts it and only the part before is parsed.
// Every size read from the file is checked against the bytes that are there before anything is
// allocated from it.
#include <pugixml.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "io_common.hpp"
#include "tviv/core/error.hpp"

namespace tviv::io {
namespace {

struct Context {
  std::string source;
  std::string_view bytes;        // the whole file
  std::size_t blob_start = 0;    // first byte after the '_' of <AppendedData>
  bool has_appended = false;
  bool appended_base64 = false;
  bool big_endian = false;
  int header_bytes = 4;
  bool zlib = false;
};

std::string where_array(const std::string& name, std::size_t byte) {
  return "array '" + name + "' (" + at_byte(byte) + ")";
}

// Parses a compressed or uncompressed binary block starting at `p` with `avail` bytes there,
// returning exactly `expected` payload bytes.
std::string parse_block(const Context& ctx, const unsigned char* p, std::size_t avail,
                        std::size_t expected, const std::string& where) {
  const std::size_t H = static_cast<std::size_t>(ctx.header_bytes);
  auto truncated = [&](std::size_t need) {
    return InputError(ctx.source, where,
                      "truncated: the data block needs " + std::to_string(need) +
                          " bytes, the file has " + std::to_string(avail));
  };
  if (avail < H) throw truncated(H);
  if (!ctx.zlib) {
    const std::uint64_t n = read_uint(p, ctx.header_bytes, ctx.big_endian);
    if (n != expected)
      throw InputError(ctx.source, where,
                       "array length mismatch: the block holds " + std::to_string(n) +
                           " bytes, the element's size needs " + std::to_string(expected));
    if (avail - H < n) throw truncated(H + n);
    return std::string(reinterpret_cast<const char*>(p + H), n);
  }
  const std::uint64_t nblocks = read_uint(p, ctx.header_bytes, ctx.big_endian);
  if (nblocks > avail / H || avail / H - nblocks < 3)
    throw InputError(ctx.source, where,
                     "truncated: the compression header claims " + std::to_string(nblocks) +
                         " blocks, more than the " + std::to_string(avail) +
                         " bytes left in the file hold");
  const std::uint64_t block_size = read_uint(p + H, ctx.header_bytes, ctx.big_endian);
  const std::uint64_t last_size = read_uint(p + 2 * H, ctx.header_bytes, ctx.big_endian);
  const std::size_t header_total = (3 + nblocks) * H;
  // Uncompressed total = (nblocks - 1) * blocksize + last (last == 0 means a full block).
  unsigned __int128 total = 0;
  if (nblocks > 0)
    total = static_cast<unsigned __int128>(nblocks - 1) * block_size +
            (last_size == 0 ? block_size : last_size);
  if (total != expected)
    throw InputError(ctx.source, where,
                     "array length mismatch: the compressed blocks hold " +
                         (total > std::numeric_limits<std::uint64_t>::max()
                              ? std::string("more than 2^64")
                              : std::to_string(static_cast<std::uint64_t>(total))) +
                         " bytes, the element's size needs " + std::to_string(expected));
  if (nblocks > 1 && last_size > block_size)
    throw InputError(ctx.source, where, "compression header: last block larger than block size");
  std::size_t offset = header_total;
  std::string out;
  std::vector<std::uint64_t> csizes(nblocks);
  for (std::uint64_t b = 0; b < nblocks; ++b) {
    csizes[b] = read_uint(p + (3 + b) * H, ctx.header_bytes, ctx.big_endian);
    if (csizes[b] > avail - offset) throw truncated(offset + csizes[b]);
    offset += csizes[b];
  }
  out.resize(expected);
  offset = header_total;
  std::size_t produced = 0;
  for (std::uint64_t b = 0; b < nblocks; ++b) {
    const std::size_t raw = (b + 1 == nblocks && last_size != 0) ? last_size : block_size;
    // zlib cannot expand data more than about 1032:1; a larger claim is a lying header.
    if (raw / 1100 > csizes[b] + 64)
      throw InputError(ctx.source, where,
                       "compression header: block " + std::to_string(b) + " claims " +
                           std::to_string(raw) + " bytes from " + std::to_string(csizes[b]));
    inflate_into(p + offset, csizes[b], out.data() + produced, raw, false, ctx.source,
                 where + ", block " + std::to_string(b));
    produced += raw;
    offset += csizes[b];
  }
  return out;
}

// Decodes base64 from `text` at `pos` far enough to hold the whole (header + payload) block.
std::string decode_base64_block(const Context& ctx, std::string_view text, std::size_t pos,
                                const std::string& where) {
  const std::size_t H = static_cast<std::size_t>(ctx.header_bytes);
  std::size_t end = pos;
  std::string d = decode_base64(text, pos, H, ctx.source, &end);
  if (d.size() < H) return d;  // parse_block reports the truncation
  const std::uint64_t first = read_uint(reinterpret_cast<const unsigned char*>(d.data()),
                                        ctx.header_bytes, ctx.big_endian);
  auto more = [&](std::uint64_t need) {
    if (d.size() < need) d += decode_base64(text, end, need - d.size(), ctx.source, &end);
  };
  if (first > text.size()) return d;  // more bytes than characters: parse_block reports it
  if (!ctx.zlib) {
    more(H + first);
    return d;
  }
  const std::uint64_t header_total = (3 + first) * H;
  more(header_total);
  if (d.size() < header_total) return d;
  std::uint64_t need = header_total;
  for (std::uint64_t b = 0; b < first; ++b) {
    const std::uint64_t c = read_uint(reinterpret_cast<const unsigned char*>(d.data()) +
                                          (3 + b) * H,
                                      ctx.header_bytes, ctx.big_endian);
    if (c > text.size()) return d;
    need += c;
  }
  more(need);
  (void)where;
  return d;
}

struct ArrayInfo {
  std::string name;
  ScalarType type = ScalarType::Float32;
  bool type_known = false;
  std::string type_name;
  int components = 1;
  std::string format;
  std::size_t node_offset = 0;  // byte offset of the element in the file
};

ArrayInfo array_info(const Context& ctx, const pugi::xml_node& node) {
  ArrayInfo info;
  info.name = node.attribute("Name").as_string();
  info.type_name = node.attribute("type").as_string();
  if (auto t = scalar_type_from_vtk_name(info.type_name)) {
    info.type = *t;
    info.type_known = true;
  }
  info.node_offset = static_cast<std::size_t>(node.offset_debug());
  const long long comps = node.attribute("NumberOfComponents").as_llong(1);
  if (comps < 1 || comps > 1024)
    throw InputError(ctx.source, where_array(info.name, info.node_offset),
                     "NumberOfComponents must be 1..1024, got " + std::to_string(comps));
  info.components = static_cast<int>(comps);
  info.format = node.attribute("format").as_string("ascii");
  return info;
}

// Decodes a DataArray of `tuples` tuples into doubles.
std::vector<double> decode_array(const Context& ctx, const pugi::xml_node& node,
                                 const ArrayInfo& info, std::uint64_t tuples) {
  const std::string where = where_array(info.name, info.node_offset);
  if (!info.type_known)
    throw InputError(ctx.source, where,
                     "unsupported data type '" + info.type_name +
                         "'; expected Int8..UInt64, Float32 or Float64");
  const std::uint64_t count = tuples * static_cast<std::uint64_t>(info.components);
  if (tuples > (std::uint64_t{1} << 40) || count > (std::uint64_t{1} << 40))
    throw InputError(ctx.source, where, "absurd array size " + std::to_string(tuples) + " tuples");
  if (info.format == "ascii") {
    return parse_numbers(node.text().get(), count, ctx.source, where);
  }
  const std::size_t expected = count * scalar_size(info.type);
  std::string payload;
  if (info.format == "binary") {
    const std::string_view text = node.text().get();
    const std::string d = decode_base64_block(ctx, text, 0, where);
    payload = parse_block(ctx, reinterpret_cast<const unsigned char*>(d.data()), d.size(),
                          expected, where);
  } else if (info.format == "appended") {
    if (!ctx.has_appended)
      throw InputError(ctx.source, where, "format=\"appended\" but the file has no AppendedData");
    const pugi::xml_attribute off = node.attribute("offset");
    if (!off) throw InputError(ctx.source, where, "appended array without an offset attribute");
    const unsigned long long offset = off.as_ullong();
    const std::size_t avail_all = ctx.bytes.size() - ctx.blob_start;
    if (offset > avail_all)
      throw InputError(ctx.source, where,
                       "truncated: appended offset " + std::to_string(offset) + " is past the " +
                           std::to_string(avail_all) + " bytes of appended data");
    if (ctx.appended_base64) {
      const std::string d =
          decode_base64_block(ctx, ctx.bytes.substr(ctx.blob_start), offset, where);
      payload = parse_block(ctx, reinterpret_cast<const unsigned char*>(d.data()), d.size(),
                            expected, where);
    } else {
      payload = parse_block(
          ctx, reinterpret_cast<const unsigned char*>(ctx.bytes.data() + ctx.blob_start + offset),
          avail_all - offset, expected, where);
    }
  } else {
    throw InputError(ctx.source, where,
                     "unknown format '" + info.format + "'; expected ascii, binary or appended");
  }
  return convert_to_double(reinterpret_cast<const unsigned char*>(payload.data()), count,
                           info.type, ctx.big_endian);
}

std::vector<std::int64_t> to_indices(const Context& ctx, const std::vector<double>& v,
                                     const std::string& what) {
  std::vector<std::int64_t> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    // Indices beyond 2^53 cannot be meant: no file holds that many points.
    if (!(v[i] >= 0 && v[i] < 9007199254740992.0) || v[i] != static_cast<double>(static_cast<std::int64_t>(v[i])))
      throw InputError(ctx.source, what + " entry " + std::to_string(i),
                       "expected a non-negative integer index");
    out[i] = static_cast<std::int64_t>(v[i]);
  }
  return out;
}

std::array<std::int64_t, 6> parse_extent(const Context& ctx, const pugi::xml_node& node,
                                         const char* attr) {
  const pugi::xml_attribute a = node.attribute(attr);
  const std::string where = std::string(node.name()) + " " + attr + " (" +
                            at_byte(static_cast<std::size_t>(node.offset_debug())) + ")";
  if (!a) throw InputError(ctx.source, where, std::string("missing attribute ") + attr);
  const std::vector<double> v = parse_numbers(a.value(), 6, ctx.source, where);
  std::array<std::int64_t, 6> e{};
  for (int i = 0; i < 6; ++i) {
    // Range first: casting a value outside int64 (or NaN) is undefined (found by fuzz_vts).
    if (!(std::abs(v[i]) <= 1e15) || v[i] != std::floor(v[i]))
      throw InputError(ctx.source, where, "extent values must be integers");
    e[i] = static_cast<std::int64_t>(v[i]);
  }
  for (int a2 = 0; a2 < 3; ++a2)
    if (e[2 * a2 + 1] < e[2 * a2])
      throw InputError(ctx.source, where,
                       "extent max below min on axis " + std::to_string(a2));
  return e;
}

Vec3 parse_vec3(const Context& ctx, const pugi::xml_node& node, const char* attr, Vec3 fallback) {
  const pugi::xml_attribute a = node.attribute(attr);
  if (!a) return fallback;
  const std::string where = std::string(node.name()) + " " + attr;
  const std::vector<double> v = parse_numbers(a.value(), 3, ctx.source, where);
  for (double x : v)
    if (!std::isfinite(x)) throw InputError(ctx.source, where, "expected finite numbers");
  return {v[0], v[1], v[2]};
}

// Reads the arrays of a PointData or CellData element.
void read_arrays(const Context& ctx, const pugi::xml_node& parent, std::uint64_t tuples,
                 bool point_data, const ReadOptions& options, Dataset& data) {
  std::vector<std::pair<std::string, int>> available;
  for (const pugi::xml_node& node : parent.children("DataArray")) {
    const ArrayInfo info = array_info(ctx, node);
    if (point_data) available.emplace_back(info.name, info.components);
    const bool wanted = point_data ? wants_array(options, info.name)
                                   : (!options.grid_only && options.array.empty());
    if (!wanted) continue;
    if (!info.type_known && options.array.empty()) {
      data.warnings.push_back("skipped array '" + info.name + "' of type " + info.type_name);
      continue;
    }
    DataArray array{info.name, info.components, decode_array(ctx, node, info, tuples)};
    (point_data ? data.point_arrays : data.cell_arrays).push_back(std::move(array));
  }
  if (point_data) require_wanted_array(available, options, ctx.source);
}

void read_field_data(const Context& ctx, const pugi::xml_node& root_kind, Dataset& data) {
  for (const pugi::xml_node& node : root_kind.child("FieldData").children("DataArray")) {
    const ArrayInfo info = array_info(ctx, node);
    if (info.name != "TimeValue") continue;
    const std::uint64_t tuples = node.attribute("NumberOfTuples").as_ullong(1);
    const std::vector<double> v = decode_array(ctx, node, info, tuples);
    if (v.empty()) continue;
    data.time = v[0];
    data.has_time = true;
  }
}

pugi::xml_node single_piece(const Context& ctx, const pugi::xml_node& kind) {
  pugi::xml_node piece = kind.child("Piece");
  if (!piece)
    throw InputError(ctx.source, std::string(kind.name()), "expected a <Piece> element");
  if (piece.next_sibling("Piece"))
    throw InputError(ctx.source, std::string(kind.name()),
                     "more than one <Piece>; only single-piece files are read");
  return piece;
}

std::vector<Vec3> read_points(const Context& ctx, const pugi::xml_node& piece,
                              std::uint64_t count) {
  const pugi::xml_node node = piece.child("Points").child("DataArray");
  if (!node)
    throw InputError(ctx.source, "Piece (" + at_byte(piece.offset_debug()) + ")",
                     "expected <Points> with a <DataArray>");
  const ArrayInfo info = array_info(ctx, node);
  if (info.components != 3)
    throw InputError(ctx.source, where_array("Points", info.node_offset),
                     "points need 3 components, got " + std::to_string(info.components));
  const std::vector<double> v = decode_array(ctx, node, info, count);
  std::vector<Vec3> pts(count);
  for (std::size_t i = 0; i < count; ++i) pts[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return pts;
}

}  // namespace

Dataset read_vtk_xml(const std::filesystem::path& file, const ReadOptions& options) {
  Context ctx;
  ctx.source = file.string();
  const std::string bytes = read_file(file);
  ctx.bytes = bytes;
  std::string xml;
  const std::size_t appended = bytes.find("<AppendedData");
  if (appended != std::string::npos) {
    const std::size_t tag_end = bytes.find('>', appended);
    if (tag_end == std::string::npos)
      throw InputError(ctx.source, at_byte(appended), "truncated inside the <AppendedData> tag");
    const std::size_t underscore = bytes.find('_', tag_end);
    if (underscore == std::string::npos)
      throw InputError(ctx.source, at_byte(tag_end + 1),
                       "expected '_' starting the appended data");
    ctx.has_appended = true;
    ctx.blob_start = underscore + 1;
    xml = bytes.substr(0, underscore) + "</AppendedData></VTKFile>";
  } else {
    xml = bytes;
  }
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(xml.data(), xml.size());
  if (!parsed)
    throw InputError(ctx.source, at_byte(static_cast<std::uint64_t>(parsed.offset)),
                     std::string("not valid VTK XML (") + parsed.description() + ")");
  const pugi::xml_node root = doc.child("VTKFile");
  if (!root) throw InputError(ctx.source, at_byte(0), "expected a <VTKFile> root element");
  const std::string byte_order = root.attribute("byte_order").as_string("LittleEndian");
  if (byte_order != "LittleEndian" && byte_order != "BigEndian")
    throw InputError(ctx.source, "VTKFile byte_order",
                     "expected LittleEndian or BigEndian, got '" + byte_order + "'");
  ctx.big_endian = byte_order == "BigEndian";
  const std::string header_type = root.attribute("header_type").as_string("UInt32");
  if (header_type != "UInt32" && header_type != "UInt64")
    throw InputError(ctx.source, "VTKFile header_type",
                     "expected UInt32 or UInt64, got '" + header_type + "'");
  ctx.header_bytes = header_type == "UInt64" ? 8 : 4;
  const std::string compressor = root.attribute("compressor").as_string();
  if (!compressor.empty() && compressor != "vtkZLibDataCompressor")
    throw InputError(ctx.source, "VTKFile compressor",
                     "unsupported compressor '" + compressor + "'; only vtkZLibDataCompressor");
  ctx.zlib = !compressor.empty();
  if (ctx.has_appended) {
    const pugi::xml_node app = root.child("AppendedData");
    const std::string encoding = app.attribute("encoding").as_string("raw");
    if (encoding != "raw" && encoding != "base64")
      throw InputError(ctx.source, "AppendedData encoding",
                       "expected raw or base64, got '" + encoding + "'");
    ctx.appended_base64 = encoding == "base64";
  }

  const std::string type = root.attribute("type").as_string();
  Dataset data;
  const pugi::xml_node kind = root.child(type.c_str());
  if (type.empty() || !kind)
    throw InputError(ctx.source, "VTKFile type",
                     "expected type ImageData, StructuredGrid or UnstructuredGrid with its "
                     "element, got '" + type + "'");
  if (type == "ImageData" || type == "StructuredGrid") {
    const pugi::xml_node piece = single_piece(ctx, kind);
    const auto e = parse_extent(ctx, piece, "Extent");
    // A WholeExtent beyond the one Piece means the file holds part of a grid (VTK reads the
    // whole grid with the rest unset). tviv reads the Piece, the part that has values, and says
    // so with both extents (issue 16), rather than giving another grid without a word.
    if (kind.attribute("WholeExtent")) {
      const auto whole = parse_extent(ctx, kind, "WholeExtent");
      if (whole != e) {
        auto text = [](const std::array<std::int64_t, 6>& x) {
          std::string t;
          for (int i = 0; i < 6; ++i) t += (i ? " " : "") + std::to_string(x[i]);
          return t;
        };
        data.warnings.push_back(type + " WholeExtent " + text(whole) +
                                " differs from its one Piece's Extent " + text(e) +
                                ": read as the Piece (VTK reads the whole extent, the rest unset)");
      }
    }
    const Index3 dims{e[1] - e[0] + 1, e[3] - e[2] + 1, e[5] - e[4] + 1};
    const std::int64_t nodes = checked_node_count(dims, ctx.source);
    if (type == "ImageData") {
      RegularGrid g;
      g.dims = dims;
      g.spacing = parse_vec3(ctx, kind, "Spacing", {1, 1, 1});
      const Vec3 origin = parse_vec3(ctx, kind, "Origin", {0, 0, 0});
      if (const pugi::xml_attribute dir = kind.attribute("Direction")) {
        const std::vector<double> d = parse_numbers(dir.value(), 9, ctx.source, "Direction");
        for (int i = 0; i < 9; ++i)
          if (d[i] != (i % 4 == 0 ? 1.0 : 0.0))
            throw InputError(ctx.source, "ImageData Direction",
                             "only axis-aligned images (identity Direction) are read");
      }
      for (int a = 0; a < 3; ++a) g.origin[a] = origin[a] + double(e[2 * a]) * g.spacing[a];
      data.grid = g;
    } else {
      CurvilinearGrid g;
      g.dims = dims;
      g.points = read_points(ctx, piece, static_cast<std::uint64_t>(nodes));
      data.grid = std::move(g);
    }
    const Index3 cdims{std::max<std::int64_t>(dims[0] - 1, 1), std::max<std::int64_t>(dims[1] - 1, 1),
                       std::max<std::int64_t>(dims[2] - 1, 1)};
    read_arrays(ctx, piece.child("PointData"), static_cast<std::uint64_t>(nodes), true, options,
                data);
    const std::uint64_t vtk_cells = static_cast<std::uint64_t>(cdims[0] * cdims[1] * cdims[2]);
    if (vtk_cells == static_cast<std::uint64_t>(cell_count(data.grid))) {
      read_arrays(ctx, piece.child("CellData"), vtk_cells, false, options, data);
    } else if (piece.child("CellData").child("DataArray")) {
      data.warnings.push_back("skipped cell arrays of a grid flat on some axis");
    }
  } else if (type == "UnstructuredGrid") {
    const pugi::xml_node piece = single_piece(ctx, kind);
    const long long n_points = piece.attribute("NumberOfPoints").as_llong(-1);
    const long long n_cells = piece.attribute("NumberOfCells").as_llong(-1);
    if (n_points < 0 || n_cells < 0 || n_points > (1ll << 34) || n_cells > (1ll << 34))
      throw InputError(ctx.source, "Piece (" + at_byte(piece.offset_debug()) + ")",
                       "expected NumberOfPoints and NumberOfCells in 0..2^34");
    TetrahedralGrid g;
    g.points = read_points(ctx, piece, static_cast<std::uint64_t>(n_points));
    const pugi::xml_node cells = piece.child("Cells");
    pugi::xml_node conn_node, off_node, type_node;
    for (const pugi::xml_node& node : cells.children("DataArray")) {
      const std::string name = node.attribute("Name").as_string();
      if (name == "connectivity") conn_node = node;
      if (name == "offsets") off_node = node;
      if (name == "types") type_node = node;
    }
    if (!conn_node || !off_node || !type_node)
      throw InputError(ctx.source, "Cells", "expected connectivity, offsets and types arrays");
    const auto offsets_end = to_indices(
        ctx, decode_array(ctx, off_node, array_info(ctx, off_node), n_cells), "offsets");
    std::vector<std::int64_t> offsets(1, 0);
    offsets.insert(offsets.end(), offsets_end.begin(), offsets_end.end());
    for (std::size_t c = 1; c < offsets.size(); ++c)
      if (offsets[c] < offsets[c - 1])
        throw InputError(ctx.source, "offsets entry " + std::to_string(c - 1),
                         "cell offsets must not decrease");
    const auto connectivity = to_indices(
        ctx,
        decode_array(ctx, conn_node, array_info(ctx, conn_node),
                     static_cast<std::uint64_t>(offsets.back())),
        "connectivity");
    std::vector<std::int64_t> types = to_indices(
        ctx, decode_array(ctx, type_node, array_info(ctx, type_node), n_cells), "types");
    CellsToTets tets = cells_to_tets(types, connectivity, offsets, g.points, ctx.source);
    g.tets = std::move(tets.tets);
    data.grid = std::move(g);
    data.warnings.insert(data.warnings.end(), tets.warnings.begin(), tets.warnings.end());
    read_arrays(ctx, piece.child("PointData"), static_cast<std::uint64_t>(n_points), true,
                options, data);
    Dataset cell_data;
    read_arrays(ctx, piece.child("CellData"), static_cast<std::uint64_t>(n_cells), false, options,
                cell_data);
    for (const DataArray& a : cell_data.cell_arrays)
      data.cell_arrays.push_back(map_cell_array(a, tets.source_cell));
  } else {
    throw InputError(ctx.source, "VTKFile type",
                     "unsupported dataset type '" + type +
                         "'; expected ImageData, StructuredGrid or UnstructuredGrid");
  }
  read_field_data(ctx, kind, data);
  finish_dataset(data, options, ctx.source);
  return data;
}

}  // namespace tviv::io
