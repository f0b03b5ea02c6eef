// tviv validate --volume FILE: the checks of validate/external_volume.hpp on a volume another
// program may have made, against the data (--data, --steps, --alpha, --beta) it claims to come
// from. A .tv4 is checked against the series (all of it after --steps), read pair by pair
// (validate_external_volume4_file; a note line says so, or why it was read whole); a
// tetrahedral .vtu/.vtk is a 3D interval volume of one time step, the one step the series has
// after --steps, on a regular, curvilinear or tetrahedral grid.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>
#include <optional>

#include "cli.hpp"
#include "series_arg.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"
#include "tviv/geometry/extract_io.hpp"
#include "tviv/validate/external_volume.hpp"

namespace tviv::cli {

struct ExtractArgs;
const SeriesArgs& extraction_series_args(const ExtractArgs& a);
double extraction_alpha(const ExtractArgs& a);
double extraction_beta(const ExtractArgs& a);
std::optional<std::pair<double, std::string>> expected_volume(const ExtractArgs& a,
                                                              const TimeSeries& series);

namespace {

std::string extension_of(const std::string& file) {
  std::string e = std::filesystem::path(file).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// The tetrahedra of a .vtu / .vtk, refusing what the checks cannot see as written: any cell but
// a linear tetrahedron (the reader would split wedges, pyramids and quadratic tetrahedra,
// reorienting the pieces).
TetrahedralGrid read_tetrahedra(const std::string& file) {
  Dataset data;
  try {
    ReadOptions ro;
    ro.grid_only = true;
    data = read_dataset(file, ro);
  } catch (const InputError& e) {
    if (e.detail().rfind("cell type ", 0) != 0) throw;
    throw InputError(file, e.where(),
                     e.detail().substr(0, e.detail().find(';')) +
                         ": --volume checks tetrahedral meshes only (tetrahedralize it first)");
  }
  for (const std::string& w : data.warnings)
    if (w.rfind("split ", 0) == 0)
      throw InputError(file, "", "holds cells other than linear tetrahedra (the reader " + w +
                                     "): --volume checks tetrahedral meshes only (tetrahedralize it first)");
  auto* tets = std::get_if<TetrahedralGrid>(&data.grid);
  if (!tets)
    throw InputError(file, "", "a " + grid_kind_name(grid_kind(data.grid)) +
                                   " grid, not a tetrahedral mesh: --volume takes a .tv4 or a "
                                   "tetrahedral .vtu/.vtk");
  return std::move(*tets);
}

}  // namespace

int run_validate_volume(const ExtractArgs& a, const std::string& volume, double volume_tolerance,
                        bool json, bool quiet) {
  const double alpha = extraction_alpha(a), beta = extraction_beta(a);
  check_interval(alpha, beta);
  const std::string ext = extension_of(volume);
  if (ext != ".tv4" && ext != ".vtu" && ext != ".vtk")
    throw InputError(volume, "--volume", "expected a .tv4, .vtu or .vtk volume file");
  // The volume is read first: a broken volume file is named before the data is opened.
  // A .tv4 is checked as it is read, pair by pair (validate_external_volume4_file); opening it
  // checks the file as a whole (sizes, checksum) without holding it.
  std::optional<SimplexMeshFileReader> file4;
  std::optional<TetrahedralGrid> mesh3;
  if (ext == ".tv4") file4.emplace(volume);
  else mesh3 = read_tetrahedra(volume);
  const TimeSeries series = open_series_arg(extraction_series_args(a));
  ExternalVolumeOptions options;
  options.source = volume;
  if (!(volume_tolerance >= 0))
    throw InputError("", "--volume-tolerance", "must be a number >= 0");
  options.volume_relative_tolerance = volume_tolerance;
  ConsistencyReport r;
  std::string what;
  std::string note;
  if (file4) {
    if (series.step_count() < 2)
      throw InputError(volume, "--steps", "a .tv4 spans time steps; the data has only " +
                                              std::to_string(series.step_count()) + " step");
    if (const auto e = expected_volume(a, series)) {
      options.expected_volume = e->first;
      options.expected_volume_what = e->second;
    }
    ExternalVolumeFileReport f = validate_external_volume4_file(*file4, volume, series, alpha, beta, options);
    r = std::move(f.report);
    what = std::to_string(r.simplices) + " 4-simplices over " +
           std::to_string(series.step_count()) + " steps";
    note = f.streamed ? "checked pair by pair (" + std::to_string(f.pairs) + " step pairs, at most " +
                            std::to_string(f.largest_pair_simplices) + " simplices held)"
                      : "read whole: not in pair order (" + f.why_not + ")";
  } else {
    const TetrahedralGrid& mesh = *mesh3;
    if (series.step_count() != 1)
      throw InputError(volume, "--steps", "a 3D volume is one time step; the data has " +
                                              std::to_string(series.step_count()) +
                                              " steps: choose one with --steps k");
    const std::vector<double> values = series.values(0);
    r = validate_external_volume3(mesh, series.grid(), values, alpha, beta, options);
    what = std::to_string(r.simplices) + " tetrahedra at t = " + std::to_string(series.time(0));
  }
  print_series_warnings("validate", series, quiet);
  if (json) {
    const nlohmann::json report = {{"command", "validate"},
                                   {"volume", volume},
                                   {"alpha", alpha},
                                   {"beta", beta},
                                   {"simplices", r.simplices},
                                   {"vertices", r.vertices},
                                   {"reading", note},
                                   {"validation", report_json(r)},
                                   {"warnings", series.warnings()}};
    std::cout << report.dump(2) << "\n";
  } else {
    if (!note.empty()) std::cout << "note  " << note << "\n";
    std::cout << r.summary() << (r.passed() ? "PASS" : "FAIL") << ": " << volume << ": " << what
              << "\n";
  }
  return r.passed() ? kExitOk : kExitCheckFailed;
}

}  // namespace tviv::cli
