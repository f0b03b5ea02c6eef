#pragma once
// VTK XML writing with a chosen encoding, and .pvd collections. write_dataset uses the default
// options (appended raw, zlib, UInt64 headers); the others exist so that every encoding the
// readers accept can be produced and read back.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "tviv/core/dataset.hpp"

namespace tviv {

enum class VtkXmlEncoding {
  Ascii,           // format="ascii", shortest round-trip decimal text
  Base64,          // format="binary": inline base64
  AppendedRaw,     // format="appended", <AppendedData encoding="raw">
  AppendedBase64,  // format="appended", <AppendedData encoding="base64">
};

struct VtkXmlWriteOptions {
  VtkXmlEncoding encoding = VtkXmlEncoding::AppendedRaw;
  bool zlib = true;            // vtkZLibDataCompressor blocks (binary encodings only)
  bool header_uint64 = true;   // header_type UInt64 (else UInt32)
  std::size_t block_size = 32768;  // uncompressed bytes per zlib block (VTK's default)
  int zlib_level = 1;  // 1 = fastest; see bench/RESULTS.md (io) for the size/speed trade-off
};

// Writes .vti / .vts / .vtu by extension (see write_dataset), atomically.
void write_vtk_xml(const std::filesystem::path& file, const Dataset& data,
                   const VtkXmlWriteOptions& options = {});

// The XML text of the file write_vtk_xml writes (for tests and in-memory use).
std::string vtk_xml_text(const Dataset& data, const std::string& extension,
                         const VtkXmlWriteOptions& options = {});

// Writes a .pvd collection of (time, file) entries; file names are written as given (relative
// to the .pvd's folder), times in shortest round-trip form.
void write_pvd(const std::filesystem::path& pvd,
               const std::vector<std::pair<double, std::string>>& entries);

}  // namespace tviv
