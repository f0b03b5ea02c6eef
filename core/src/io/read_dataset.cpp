// read_dataset: picks the reader from ReadOptions::format or the file extension.
#include "io_common.hpp"
#include "tviv/core/error.hpp"

namespace tviv {
namespace {

bool is_plot3d_extension(const std::string& ext) {
  return ext == ".xyz" || ext == ".x" || ext == ".g" || ext == ".grid" || ext == ".bin" ||
         ext == ".q" || ext == ".f" || ext == ".fun" || ext == ".p3d";
}

}  // namespace

Dataset read_dataset(const std::string& spec, const ReadOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::string format = io::lower(options.format);
  // A PLOT3D pair "GRID+SOLUTION": split at a '+' where both sides exist (file names may
  // themselves hold '+', so the whole spec is tried as a file first).
  if (!fs::exists(spec, ec) && spec.find('+') != std::string::npos) {
    std::size_t plus = spec.find('+');
    std::size_t chosen = std::string::npos;
    for (; plus != std::string::npos; plus = spec.find('+', plus + 1))
      if (fs::exists(spec.substr(0, plus), ec)) {
        chosen = plus;
        if (fs::exists(spec.substr(plus + 1), ec)) break;
      }
    if (chosen == std::string::npos) chosen = spec.find('+');
    if (!format.empty() && format != "plot3d")
      throw InputError(spec, "", "a GRID+SOLUTION pair is PLOT3D, not " + format);
    return io::read_plot3d(spec.substr(0, chosen), spec.substr(chosen + 1), options);
  }
  const fs::path file(spec);
  const std::string ext = io::lower(file.extension().string());
  if (format.empty()) {
    if (ext == ".vti" || ext == ".vts" || ext == ".vtu") format = "vtkxml";
    else if (ext == ".vtk") format = "vtk";
    else if (ext == ".nrrd" || ext == ".nhdr") format = "nrrd";
    else if (ext == ".raw") format = "raw";
    else if (is_plot3d_extension(ext)) format = "plot3d";
    else if (!fs::exists(file, ec)) throw InputError(spec, "", "file not found");
    else
      throw InputError(spec, "",
                       "unknown file type '" + ext +
                           "'; expected .vti .vts .vtu .vtk .nrrd .nhdr .raw or PLOT3D "
                           "(.xyz/.x/.bin, GRID+Q)");
  }
  if (format == "vti" || format == "vts" || format == "vtu" || format == "vtkxml")
    return io::read_vtk_xml(file, options);
  if (format == "vtk") return io::read_vtk_legacy(file, options);
  if (format == "nrrd" || format == "nhdr") return io::read_nrrd(file, options);
  if (format == "raw") return io::read_raw(file, options);
  if (format == "plot3d") {
    if (ext == ".q" || ext == ".f" || ext == ".fun")
      throw InputError(spec, "",
                       "a PLOT3D solution needs its grid: give GRID+SOLUTION (e.g. grid.xyz+" +
                           file.filename().string() + ")");
    return io::read_plot3d(file, {}, options);
  }
  throw InputError(spec, "format",
                   "unknown format '" + options.format +
                       "'; expected vti, vts, vtu, vtk, plot3d, nrrd or raw");
}

}  // namespace tviv
