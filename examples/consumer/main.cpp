// tviv_consumer: reads a time series, extracts its interval volume alpha <= f <= beta, checks the
// volume's consistency, projects it along t and prints the counts. Built against an installed
// tviv (CMakeLists.txt beside this file); the calls are those of the pipeline API.
//
//   tviv_consumer SERIES ALPHA BETA [--dims N] [--steps S]
//
// SERIES is a file (.pvd, .csv, .vti, ... as `tviv extract --data` reads one) or the name of a
// synthetic field (`tviv synth --list`, optionally as synthetic:NAME; --dims and --steps size
// it). Prints one "key value" line
// per count and a verdict; exit 0 if every check passes, 1 if one fails, 2 on bad input (one
// error line on standard error, nothing on standard output).
#include <charconv>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/validate/consistency.hpp"

namespace {

constexpr int kExitChecksFailed = 1;
constexpr int kExitBadInput = 2;

struct Arguments {
  std::string series;
  double alpha = 0, beta = 0;
  tviv::SyntheticOptions synthetic;
};

template <typename Number>
Number parse_number(std::string_view text, const std::string& what) {
  Number value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size())
    throw tviv::InputError("", what, "'" + std::string(text) + "' is not a number");
  return value;
}

Arguments parse_arguments(int argc, char** argv) {
  std::vector<std::string_view> positional;
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--dims" || arg == "--steps") {
      if (i + 1 == argc) throw tviv::InputError("", std::string(arg), "needs a value");
      const int n = parse_number<int>(argv[++i], std::string(arg));
      if (arg == "--dims") a.synthetic.dims = {n, n, n};
      else a.synthetic.steps = n;
    } else if (arg.starts_with("--")) {
      throw tviv::InputError("", std::string(arg), "unknown option");
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 3)
    throw tviv::InputError("", "", "usage: tviv_consumer SERIES ALPHA BETA [--dims N] [--steps S]");
  a.series = positional[0];
  a.alpha = parse_number<double>(positional[1], "ALPHA");
  a.beta = parse_number<double>(positional[2], "BETA");
  if (!(a.alpha <= a.beta)) throw tviv::InputError("", "ALPHA, BETA", "needs alpha <= beta");
  return a;
}

tviv::TimeSeries open(const Arguments& a) {
  std::string name = a.series;  // "synthetic:NAME" as `tviv --data` takes it, or NAME
  if (name.starts_with("synthetic:")) name.erase(0, std::string_view("synthetic:").size());
  tviv::TimeSeries series = tviv::is_synthetic_name(name)
                                ? tviv::make_synthetic_series(name, a.synthetic)
                                : tviv::open_series({a.series});
  if (series.step_count() < 2)
    throw tviv::InputError(a.series, "", "an interval volume needs at least two time steps");
  return series;
}

int run(const Arguments& a) {
  const tviv::TimeSeries series = open(a);
  const std::size_t last_step = series.step_count() - 1;

  // Extraction with the grid's own interval table, kept for the facet certificate below.
  const tviv::GridTables tables = tviv::make_grid_tables(series.grid());
  tviv::ExtractStats extract_stats;
  const tviv::SimplexMesh4 volume = tviv::extract_interval_volume(
      series, tables.view(), tviv::interval_options(a.alpha, a.beta), &extract_stats);

  // The checks `tviv extract` runs: facets (certified against the table) and orientations.
  tviv::ValidateOptions checks;
  checks.tetgen = false;  // also leaves out the end-step surface checks, as `tviv extract` does
  const tviv::ConsistencyReport report = tviv::validate_interval_volume(
      volume, tviv::volume_context(series, 0, last_step, a.alpha, a.beta), checks,
      tviv::FacetCheckForm{tables.interval.get(), false, &series});

  // Projection along t (the default direction) into tetrahedra carrying t and dt.
  tviv::ProjectStats project_stats;
  const tviv::ThickTetMesh tets =
      tviv::project_simplices(volume, tviv::projection_options(series.grid()),
                              tviv::ProjectionKernel::filtered, &project_stats);

  std::ostringstream out;  // printed whole, so that an error leaves no partial output
  out << "steps " << series.step_count() << "\n"
      << "simplices " << volume.simplices.size() << "\n"
      << "tetrahedra " << tets.tets.size() << "\n";
  for (const auto& check : report.checks)
    out << "check " << check.name << " " << (check.passed ? "PASS" : "FAIL") << "\n";
  out << "verdict " << (report.passed() ? "PASS" : "FAIL") << "\n";
  std::cout << out.str();
  return report.passed() ? EXIT_SUCCESS : kExitChecksFailed;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse_arguments(argc, argv));
  } catch (const tviv::InputError& e) {
    std::cerr << "tviv_consumer: " << e.what() << "\n";
    return kExitBadInput;
  }
}
