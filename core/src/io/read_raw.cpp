// Raw reader: a headerless block of values whose dims, type, byte order and leading header
// size come from ReadOptions. The file size must match exactly, so that wrong dims or type are
// an error rather than a silently shifted field.
#include "io_common.hpp"
#include "tviv/core/error.hpp"

namespace tviv::io {

Dataset read_raw(const std::filesystem::path& file, const ReadOptions& options) {
  const std::string source = file.string();
  if (options.raw_dims[0] == 0 && options.raw_dims[1] == 0 && options.raw_dims[2] == 0)
    throw InputError(source, "", "a raw file needs its dimensions (ReadOptions::raw_dims / --raw-dims)");
  const std::int64_t n = checked_node_count(options.raw_dims, source);
  const std::optional<ScalarType> type = scalar_type_from_plain_name(options.raw_type);
  if (!type)
    throw InputError(source, "type",
                     "unknown raw type '" + options.raw_type +
                         "'; expected int8, uint8, int16, uint16, int32, uint32, int64, uint64, "
                         "float32 or float64");
  if (options.raw_header_bytes < 0)
    throw InputError(source, "header", "header bytes must not be negative");
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) throw InputError(source, "", std::filesystem::exists(file, ec) ? "cannot read size" : "file not found");
  const std::uint64_t need = static_cast<std::uint64_t>(options.raw_header_bytes) +
                             static_cast<std::uint64_t>(n) * scalar_size(*type);
  if (size != need)
    throw InputError(source, at_byte(std::min<std::uint64_t>(size, need)),
                     (size < need ? "truncated: " : "too long: ") + std::to_string(options.raw_header_bytes) +
                         " header bytes + " + std::to_string(options.raw_dims[0]) + " x " +
                         std::to_string(options.raw_dims[1]) + " x " +
                         std::to_string(options.raw_dims[2]) + " " + options.raw_type +
                         " values need " + std::to_string(need) + " bytes, the file has " +
                         std::to_string(size));
  const std::string bytes = read_file(file);
  if (bytes.size() != need) throw InputError(source, "", "file changed while reading");
  Dataset data;
  data.grid = RegularGrid{options.raw_dims, {0, 0, 0}, {1, 1, 1}};
  const std::string name = "values";  // raw files carry no name
  require_wanted_array({{name, 1}}, options, source);
  if (wants_array(options, name))
    data.point_arrays.push_back(
        {name, 1,
         convert_to_double(reinterpret_cast<const unsigned char*>(bytes.data()) + options.raw_header_bytes,
                           static_cast<std::size_t>(n), *type, options.raw_big_endian)});
  finish_dataset(data, options, source);
  return data;
}

}  // namespace tviv::io
