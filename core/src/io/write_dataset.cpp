// write_dataset: picks the writer by the file's extension and the encoding by WriteOptions.
#include "io_common.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io_vtk.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void unknown_encoding(const fs::path& file, const std::string& encoding,
                                   const char* known) {
  throw InputError(file.string(), "encoding",
                   "unknown encoding '" + encoding + "' for " +
                       io::lower(file.extension().string()) + " (expected " + known + ")");
}

std::string nrrd_encoding(const fs::path& file, const WriteOptions& options) {
  const std::string e = options.encoding.empty() ? "raw" : io::lower(options.encoding);
  if (e != "raw" && e != "gzip") unknown_encoding(file, options.encoding, "raw or gzip");
  return e;
}

// The data file of a detached .nhdr header: STEM.raw (or .raw.gz) beside it.
fs::path nhdr_data_file(const fs::path& header, const WriteOptions& options) {
  return header.parent_path() /
         (header.stem().string() + (nrrd_encoding(header, options) == "gzip" ? ".raw.gz" : ".raw"));
}

void write_bytes(const fs::path& file, const std::string& bytes) {
  write_file_atomically(file, [&](std::ostream& out) { out.write(bytes.data(), bytes.size()); });
}

}  // namespace

std::vector<fs::path> dataset_files(const fs::path& file, const WriteOptions& options) {
  if (io::lower(file.extension().string()) == ".nhdr") return {file, nhdr_data_file(file, options)};
  return {file};
}

void write_dataset(const fs::path& file, const Dataset& data, const WriteOptions& options) {
  const std::string ext = io::lower(file.extension().string());
  const std::string encoding = io::lower(options.encoding);
  if (ext == ".vti" || ext == ".vts" || ext == ".vtu") {
    VtkXmlWriteOptions xml;
    if (encoding == "raw") xml.zlib = false;
    else if (encoding == "base64") xml.encoding = VtkXmlEncoding::Base64;
    else if (encoding == "ascii") xml.encoding = VtkXmlEncoding::Ascii;
    else if (!encoding.empty() && encoding != "zlib")
      unknown_encoding(file, options.encoding, "zlib, raw, base64 or ascii");
    write_vtk_xml(file, data, xml);
    return;
  }
  if (ext == ".vtk") {
    if (!encoding.empty() && encoding != "binary" && encoding != "ascii")
      unknown_encoding(file, options.encoding, "binary or ascii");
    write_bytes(file, io::vtk_legacy_bytes(data, encoding != "ascii", file.string()));
    return;
  }
  if (ext == ".nrrd" || ext == ".nhdr") {
    io::NrrdWriteOptions nrrd;
    nrrd.encoding = nrrd_encoding(file, options);
    if (ext == ".nrrd") {
      const io::NrrdParts parts = io::nrrd_parts(data, nrrd, file.string());
      write_bytes(file, parts.header + parts.data);
      return;
    }
    const fs::path data_file = nhdr_data_file(file, options);
    nrrd.data_file = data_file.filename().string();
    const io::NrrdParts parts = io::nrrd_parts(data, nrrd, file.string());
    write_bytes(data_file, parts.data);
    try {
      write_bytes(file, parts.header);
    } catch (...) {
      std::error_code ignored;
      fs::remove(data_file, ignored);  // no data file without its header
      throw;
    }
    return;
  }
  throw InputError(file.string(), "",
                   "cannot write '" + ext + "' files; expected .vti, .vts, .vtu, .vtk, .nrrd or .nhdr");
}

}  // namespace tviv
