#pragma once
// Helpers shared by the readers and writers (private to tviv_core): whole-file reading, scalar
// types and byte-order conversion, base64, zlib, number parsing, and the cell filter that turns
// VTK cells into tetrahedra.
#include <array>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tviv/core/dataset.hpp"
#include "tviv/core/io.hpp"

namespace tviv::io {

// The shortest text that reads back as exactly v (std::to_chars): the writers' numbers.
inline std::string round_trip_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

enum class ScalarType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

std::size_t scalar_size(ScalarType type);
std::string vtk_type_name(ScalarType type);  // "Float32", "Int64", ...
std::optional<ScalarType> scalar_type_from_vtk_name(std::string_view name);   // VTK XML names
std::optional<ScalarType> scalar_type_from_plain_name(std::string_view name);  // int8..float64

// Converts `count` packed values of `type` in the given byte order to doubles.
void convert_to_double(const unsigned char* src, std::size_t count, ScalarType type,
                       bool big_endian, double* dst);
std::vector<double> convert_to_double(const unsigned char* src, std::size_t count,
                                      ScalarType type, bool big_endian);

// Reads an unsigned integer of `bytes` (4 or 8) bytes.
std::uint64_t read_uint(const unsigned char* src, int bytes, bool big_endian);

// The whole file; InputError naming `file` if it is missing or unreadable.
std::string read_file(const std::filesystem::path& file);

// Base64 decoding of `text` from `pos`, group by group (so that separately padded streams that
// were concatenated decode to the concatenation of their bytes), stopping once `max_bytes`
// bytes are out or the text ends ('<' or end). Whitespace is skipped. Sets `end` to the position
// after the last group used. Throws InputError on a character outside the alphabet.
std::string decode_base64(std::string_view text, std::size_t pos, std::size_t max_bytes,
                          const std::string& source, std::size_t* end = nullptr);
std::string encode_base64(std::string_view bytes);

// Inflates a zlib (or gzip) stream into dst, which must come out exactly `expected` bytes long.
void inflate_into(const unsigned char* src, std::size_t size, char* dst, std::size_t expected,
                  bool gzip, const std::string& source, const std::string& where);
// Inflates a zlib stream (or gzip if `gzip`) that must produce exactly `expected` bytes.
std::string inflate_exact(const unsigned char* src, std::size_t size, std::size_t expected,
                          bool gzip, const std::string& source, const std::string& where);

// Parses whitespace-separated numbers from `text`, exactly `count` of them (InputError
// otherwise, with `where_base` and the number's index).
std::vector<double> parse_numbers(std::string_view text, std::size_t count,
                                  const std::string& source, const std::string& where);

// Parses one number token; false if it is not a number.
bool parse_double(std::string_view token, double& out);

// VTK cell types to tetrahedra. Tetrahedra (10) are kept; quadratic tetrahedra (24) are split
// at their mid-edge nodes into 8 linear tetrahedra (so every node's value is used); wedges (13)
// and pyramids (14) into 3 and 2 tetrahedra, conforming across shared faces; cells of
// dimension below 3 are skipped with a warning; any other 3D cell is an InputError naming it.
struct CellsToTets {
  std::vector<std::array<std::int64_t, 4>> tets;
  std::vector<std::int64_t> source_cell;  // for each tet, the cell it came from
  std::vector<std::string> warnings;
};
CellsToTets cells_to_tets(const std::vector<std::int64_t>& types,
                          const std::vector<std::int64_t>& connectivity,
                          const std::vector<std::int64_t>& offsets,  // cell c: [offsets[c], offsets[c+1])
                          const std::vector<Vec3>& points, const std::string& source);

// Takes per-cell arrays to per-tet arrays through `source_cell`.
DataArray map_cell_array(const DataArray& array, const std::vector<std::int64_t>& source_cell);

// After a reader: checks the grid, array lengths and (unless allowed) finiteness.
void finish_dataset(Dataset& data, const ReadOptions& options, const std::string& source);

// True when `options` asks for this point array to be decoded.
bool wants_array(const ReadOptions& options, const std::string& name);
// Base name of ReadOptions::array ("rho:1" -> "rho").
std::string wanted_base_name(const ReadOptions& options);
// InputError listing `available` (name, components) when ReadOptions::array names none of them.
void require_wanted_array(const std::vector<std::pair<std::string, int>>& available,
                          const ReadOptions& options, const std::string& source);

// True when every value is exactly a float (NaN and infinities included), so that writing the
// array as float32 reads back bit-identical.
bool exactly_floats(const std::vector<double>& values);

// The bytes of a VTK legacy file (write_vtk_legacy.cpp); `target` names it in errors.
std::string vtk_legacy_bytes(const Dataset& data, bool binary, const std::string& target);

// A NRRD file's header and (encoded) data (write_nrrd.cpp). With `data_file` set the header
// names it (a detached header); else the data follows the header in the same file.
struct NrrdWriteOptions {
  std::string encoding = "raw";  // raw | gzip
  std::string data_file;
};
struct NrrdParts {
  std::string header, data;
};
NrrdParts nrrd_parts(const Dataset& data, const NrrdWriteOptions& options,
                     const std::string& target);

std::string lower(std::string_view s);
std::string trim(std::string_view s);

// Per-format readers (spec is one file; PLOT3D takes grid and optional solution).
Dataset read_vtk_xml(const std::filesystem::path& file, const ReadOptions& options);
Dataset read_vtk_legacy(const std::filesystem::path& file, const ReadOptions& options);
Dataset read_plot3d(const std::filesystem::path& grid, const std::filesystem::path& solution,
                    const ReadOptions& options);
Dataset read_nrrd(const std::filesystem::path& file, const ReadOptions& options);
Dataset read_raw(const std::filesystem::path& file, const ReadOptions& options);

}  // namespace tviv::io
