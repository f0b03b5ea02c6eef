// tviv info FILE...: grid kind, dimensions, bounds, value range and time steps of each input;
// for a .tv4 (4D interval volume) its counts, bounds, steps, interval, version and checksum.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <set>

#include "cli.hpp"
#include "series_arg.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/extract_io.hpp"

namespace tviv::cli {

namespace {

bool is_series_file(const std::string& spec) {
  auto ends_with = [&spec](const char* ext) {
    const std::string e(ext);
    return spec.size() >= e.size() && spec.compare(spec.size() - e.size(), e.size(), e) == 0;
  };
  return ends_with(".pvd") || ends_with(".csv");
}

nlohmann::json describe_series(const std::string& spec, const TimeSeries& series) {
  const Grid& grid = series.grid();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t k = 0; k < series.step_count(); ++k) {
    const std::vector<double> v = series.values(k);
    const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
    if (mn != v.end()) {
      lo = std::min(lo, *mn);
      hi = std::max(hi, *mx);
    }
  }
  const auto bounds = grid_bounds(grid);
  nlohmann::json times = nlohmann::json::array();
  for (std::size_t k = 0; k < series.step_count(); ++k) times.push_back(series.time(k));
  const Index3 dims = grid_dims(grid);
  return {{"file", spec},
          {"grid", grid_kind_name(grid_kind(grid))},
          {"dims", {dims[0], dims[1], dims[2]}},
          {"nodes", node_count(grid)},
          {"cells", cell_count(grid)},
          {"bounds", {{bounds[0][0], bounds[0][1], bounds[0][2]}, {bounds[1][0], bounds[1][1], bounds[1][2]}}},
          {"array", series.array_name()},
          {"range", {lo, hi}},
          {"steps", series.step_count()},
          {"times", times}};
}

bool is_volume_file(const std::string& spec) {
  return spec.size() >= 4 && spec.compare(spec.size() - 4, 4, ".tv4") == 0;
}

// A .tv4 read whole (the read checks the checksum; a mismatch is bad input, exit 2). The file
// does not store alpha and beta as fields, but every crossing vertex carries its isovalue.
nlohmann::json describe_volume(const std::string& spec) {
  SimplexMeshFileInfo file;
  const SimplexMesh4 m = read_simplex_mesh(spec, &file);
  std::array<double, 4> lo, hi;
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  std::set<double> times;
  std::optional<double> alpha, beta;
  std::uint64_t nodes = 0;
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    for (int c = 0; c < 4; ++c) {
      lo[c] = std::min(lo[c], m.points[i][c]);
      hi[c] = std::max(hi[c], m.points[i][c]);
    }
    if (m.keys[i].is_node()) {
      ++nodes;
      times.insert(m.points[i][3]);
    } else {
      (m.keys[i].level ? beta : alpha) = m.values[i];
    }
  }
  for (int c = 0; c < 3; ++c) lo[c] += m.origin[c], hi[c] += m.origin[c];  // world bounds
  char checksum[17];
  std::snprintf(checksum, sizeof checksum, "%016llx", static_cast<unsigned long long>(file.checksum));
  nlohmann::json j = {{"file", spec},
                      {"kind", "4D interval volume (.tv4)"},
                      {"version", file.version},
                      {"bytes", file.bytes},
                      {"checksum", std::string(checksum)},
                      {"checksum_ok", true},
                      {"simplices", m.simplices.size()},
                      {"points", m.points.size()},
                      {"node_points", nodes},
                      {"total_4_volume", total_volume4(m)},
                      {"steps_with_nodes", times.size()}};
  if (!m.points.empty()) {
    j["bounds"] = {{lo[0], lo[1], lo[2], lo[3]}, {hi[0], hi[1], hi[2], hi[3]}};
    j["times"] = {lo[3], hi[3]};
  }
  j["alpha"] = alpha ? nlohmann::json(*alpha) : nlohmann::json(nullptr);
  j["beta"] = beta ? nlohmann::json(*beta) : nlohmann::json(nullptr);
  return j;
}

void print_volume_text(const nlohmann::json& j) {
  auto or_none = [](const nlohmann::json& v) { return v.is_null() ? std::string("(no crossing)") : v.dump(); };
  std::cout << j["file"].get<std::string>() << "\n"
            << "  volume: " << j["kind"].get<std::string>() << ", version " << j["version"]
            << ", " << j["bytes"] << " bytes, checksum " << j["checksum"].get<std::string>()
            << " (FNV-1a 64, ok)\n"
            << "  mesh:   " << j["simplices"] << " 4-simplices, " << j["points"] << " points ("
            << j["node_points"] << " grid nodes), total 4-volume " << j["total_4_volume"] << "\n";
  if (j.contains("bounds"))
    std::cout << "  bounds: " << j["bounds"][0].dump() << " to " << j["bounds"][1].dump()
              << " (x, y, z, t)\n"
              << "  time:   " << j["times"][0] << " to " << j["times"][1] << "; nodes at "
              << j["steps_with_nodes"] << " distinct times\n";
  std::cout << "  interval: alpha " << or_none(j["alpha"]) << ", beta " << or_none(j["beta"])
            << " (from the crossing vertices)\n";
}

void print_text(const nlohmann::json& j) {
  std::cout << j["file"].get<std::string>() << "\n"
            << "  grid:   " << j["grid"].get<std::string>() << " " << j["dims"][0] << " x "
            << j["dims"][1] << " x " << j["dims"][2] << " (" << j["nodes"] << " nodes, "
            << j["cells"] << " cells)\n"
            << "  bounds: " << j["bounds"][0].dump() << " to " << j["bounds"][1].dump() << "\n"
            << "  array:  '" << j["array"].get<std::string>() << "' range " << j["range"][0]
            << " to " << j["range"][1] << "\n"
            << "  steps:  " << j["steps"] << " at times " << j["times"].dump() << "\n";
  if (j.contains("arrays")) std::cout << "  arrays: " << j["arrays"].dump() << "\n";
}

}  // namespace

void register_info(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("info", "describe grids, value ranges and time steps, or a .tv4 volume");
  struct Args {
    std::vector<std::string> files;
    std::string array;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  sub->add_option("FILE", args->files,
                  "data files, series (.pvd, .csv), GRID+Q pairs, synthetic field names or .tv4 volumes")
      ->required();
  sub->add_option("--array", args->array, "scalar point array (NAME or NAME:component)");
  sub->add_flag("--json", args->json, "one JSON object per input, one per line");
  ctx.add(sub, [args, &ctx] {
    for (const std::string& spec : args->files) {
      nlohmann::json j;
      std::string name = spec.rfind("synthetic:", 0) == 0 ? spec.substr(10) : spec;
      if (is_volume_file(spec)) {
        j = describe_volume(spec);
        if (args->json) std::cout << j.dump() << "\n";
        else print_volume_text(j);
        continue;
      }
      if (is_synthetic_name(name)) {
        j = describe_series(spec, make_synthetic_series(name));
      } else if (is_series_file(spec)) {
        SeriesOptions options;
        options.array = args->array;
        const TimeSeries series = open_series({spec}, options);
        j = describe_series(spec, series);
        // The series' reader warnings (a CSV path found by name, the step files' own), as a
        // single file's below: in the JSON and on standard error.
        j["warnings"] = series.warnings();
        print_series_warnings("info", series, ctx.common.quiet);
      } else {
        const Dataset data = read_dataset(spec);
        std::vector<double> values = select_scalar(data, args->array, spec);
        std::string chosen = args->array;
        if (chosen.empty())
          for (const DataArray& a : data.point_arrays)
            if (a.components == 1) {
              chosen = a.name;
              break;
            }
        check_finite(values, spec, chosen);
        const std::vector<double> times{data.has_time ? data.time : 0.0};
        j = describe_series(spec, make_in_memory_series(data.grid, times, {std::move(values)}, chosen));
        nlohmann::json arrays = nlohmann::json::array();
        for (const DataArray& a : data.point_arrays)
          arrays.push_back({{"name", a.name}, {"components", a.components}});
        j["arrays"] = arrays;
        // What the reader changed or skipped (cells dropped or split, arrays of unknown type):
        // in the JSON, and one stderr line each so that a plain `tviv info` shows it too.
        j["warnings"] = data.warnings;
        if (!ctx.common.quiet)
          for (const std::string& w : data.warnings)
            std::cerr << "tviv info: " << spec << ": warning: " << w << "\n";
      }
      if (args->json) std::cout << j.dump() << "\n";
      else print_text(j);
    }
    return kExitOk;
  });
}

}  // namespace tviv::cli
