// tviv info FILE...: grid kind, dimensions, bounds, value range and time steps of each input.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <limits>

#include "cli.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"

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
  auto* sub = app.add_subcommand("info", "describe grids, value ranges and time steps");
  struct Args {
    std::vector<std::string> files;
    std::string array;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  sub->add_option("FILE", args->files,
                  "data files, series (.pvd, .csv), GRID+Q pairs or synthetic field names")
      ->required();
  sub->add_option("--array", args->array, "scalar point array (NAME or NAME:component)");
  sub->add_flag("--json", args->json, "one JSON object per input, one per line");
  ctx.add(sub, [args, &ctx] {
    for (const std::string& spec : args->files) {
      nlohmann::json j;
      std::string name = spec.rfind("synthetic:", 0) == 0 ? spec.substr(10) : spec;
      if (is_synthetic_name(name)) {
        j = describe_series(spec, make_synthetic_series(name));
      } else if (is_series_file(spec)) {
        SeriesOptions options;
        options.array = args->array;
        j = describe_series(spec, open_series({spec}, options));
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
