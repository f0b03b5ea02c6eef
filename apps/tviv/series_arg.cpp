#include "series_arg.hpp"

#include <cmath>
#include <iostream>
#include <sstream>

#include "tviv/core/derived_series.hpp"
#include "tviv/core/error.hpp"

namespace tviv::cli {

void add_series_options(CLI::App* sub, SeriesArgs& args, bool data_required) {
  auto* data = sub->add_option("--data", args.data,
                               "time series: .pvd, .csv (Time,FILE), files in order, GRID+Q "
                               "(PLOT3D), or a synthetic field name (see `tviv synth --list`)");
  if (data_required) data->required();
  sub->add_option("--array", args.array, "scalar point array (NAME or NAME:component)");
  sub->add_option("--steps", args.steps, "time steps i:j, 1-based, inclusive (default: all)");
  sub->add_option("--times", args.times, "times of the files given to --data, in order (t1,t2,...)")
      ->delimiter(',');
  sub->add_flag("--allow-nonfinite", args.allow_nonfinite, "let NaN and Inf values through");
  sub->add_option("--synth-steps", args.synthetic.steps, "synthetic fields: number of steps");
  sub->add_option("--synth-dims", args.synthetic.dims, "synthetic fields: nodes per axis (nx,ny,nz)")
      ->delimiter(',');
  sub->add_option("--variables-as-steps", args.variables_as_steps,
                  "take these arrays of the one --data file as the time steps, at t = 0, 1, ... "
                  "(NAME,NAME,...)")
      ->delimiter(',');
  sub->add_option("--scale-steps", args.scale_steps,
                  "make a steady --data field time-varying: N steps with f_k = f (1 + scale k)");
  sub->add_option("--scale", args.scale, "the scale of --scale-steps");
  sub->add_option("--resample-tetgen", args.resample_tetgen,
                  "sample a regular-grid series at the nodes of a TetGen mesh of this shape "
                  "(box or sphere) filling its box")
      ->check(CLI::IsMember({"box", "sphere"}));
  sub->add_option("--resample-max-volume", args.resample_max_volume,
                  "TetGen volume bound for --resample-tetgen (unit shape scale)")
      ->check(CLI::PositiveNumber);
}

TimeSeries open_series_arg(const SeriesArgs& args) {
  if (args.data.empty()) throw InputError("", "--data", "no data given");
  TimeSeries series;
  std::string name = args.data.front();
  if (name.rfind("synthetic:", 0) == 0) name = name.substr(10);
  if (args.data.size() == 1 && is_synthetic_name(name)) {
    series = make_synthetic_series(name, args.synthetic);
    // A synthetic field has one array, named after it; another name is a mistake to say, not
    // to ignore.
    if (!args.array.empty() && args.array != series.array_name())
      throw InputError("", "--array " + args.array,
                       "the synthetic field '" + name + "' has one scalar array, '" +
                           series.array_name() + "' (--array chooses among a file's arrays)");
  } else if (!args.variables_as_steps.empty()) {
    if (args.data.size() != 1)
      throw InputError("", "--variables-as-steps", "needs exactly one --data file");
    series = variables_as_steps(args.data.front(), args.variables_as_steps);
  } else {
    SeriesOptions options;
    options.array = args.array;
    options.allow_nonfinite = args.allow_nonfinite;
    series = open_series(args.data, options, args.times);
    if (args.scale_steps > 0) {
      TimeSeries scaled = scaled_in_time(series, args.scale_steps, args.scale);
      for (const std::string& w : series.warnings()) scaled.add_warning(w);
      series = std::move(scaled);
    }
  }
  // The derived series (scaled, resampled) are new series: they keep what the reader said.
  const std::vector<std::string> reader_warnings = series.warnings();
  if (!args.resample_tetgen.empty())
    series = sample_on_tetgen_mesh(series, args.resample_tetgen, args.resample_max_volume);
  if (series.warnings().empty())
    for (const std::string& w : reader_warnings) series.add_warning(w);
  if (args.steps.empty()) return series;
  const auto colon = args.steps.find(':');
  try {
    std::size_t used = 0;
    const long first = std::stol(args.steps.substr(0, colon), &used);
    if (used != (colon == std::string::npos ? args.steps.size() : colon)) throw std::invalid_argument("");
    long last = first;
    if (colon != std::string::npos) {
      const std::string tail = args.steps.substr(colon + 1);
      last = std::stol(tail, &used);
      if (used != tail.size()) throw std::invalid_argument("");
    }
    if (first < 1 || last < first || static_cast<std::size_t>(last) > series.step_count())
      throw InputError("", "--steps " + args.steps,
                       "must satisfy 1 <= i <= j <= " + std::to_string(series.step_count()) +
                           " (the series has " + std::to_string(series.step_count()) + " steps)");
    return series.slice(static_cast<std::size_t>(first - 1), static_cast<std::size_t>(last - 1));
  } catch (const std::logic_error&) {
    throw InputError("", "--steps " + args.steps, "expected i:j with whole numbers");
  }
}

void add_interval_options(CLI::App* sub, double& alpha, double& beta, std::vector<double>& interval) {
  sub->add_option("--alpha", alpha, "lower bound of the interval alpha <= f <= beta (required, or --interval)");
  sub->add_option("--beta", beta, "upper bound (alpha <= beta; required, or --interval)");
  sub->add_option("--interval", interval, "the interval as alpha,beta (instead of --alpha and --beta)")
      ->expected(2)
      ->delimiter(',');
}

bool resolve_interval(const CLI::App* sub, double& alpha, double& beta,
                      const std::vector<double>& interval, bool required) {
  const bool has_alpha = sub->get_option("--alpha")->count() > 0;
  const bool has_beta = sub->get_option("--beta")->count() > 0;
  const bool has_interval = sub->get_option("--interval")->count() > 0;
  if (has_interval && (has_alpha || has_beta))
    throw InputError("", "--interval", "give the interval once: --interval A,B or --alpha A --beta B");
  if (has_interval) {
    alpha = interval.at(0);
    beta = interval.at(1);
    return true;
  }
  if (has_alpha != has_beta)
    throw InputError("", has_alpha ? "--beta" : "--alpha",
                     std::string("missing (") + (has_alpha ? "--alpha" : "--beta") +
                         " is given; the interval needs both, or --interval A,B)");
  if (!has_alpha && required)
    throw InputError("", "--alpha/--beta", "the interval is required: --alpha A --beta B, or --interval A,B");
  return has_alpha;
}

void print_series_warnings(const std::string& command, const TimeSeries& series, bool quiet) {
  if (quiet) return;
  std::string text;  // one write, so that lines of parallel runs do not interleave mid-line
  for (const std::string& w : series.warnings()) text += "tviv " + command + ": warning: " + w + "\n";
  std::cerr << text;
}

void check_interval(double alpha, double beta) {
  if (!std::isfinite(alpha) || !std::isfinite(beta))
    throw InputError("", "--alpha/--beta", "interval bounds must be finite numbers");
  if (alpha > beta)
    throw InputError("", "--alpha/--beta",
                     "alpha (" + std::to_string(alpha) + ") must not exceed beta (" +
                         std::to_string(beta) + ")");
}

void warn_if_empty_volume(const std::string& command, std::uint64_t simplices, double alpha,
                          double beta) {
  if (simplices > 0) return;
  std::ostringstream os;
  os.precision(10);
  os << "tviv " << command << ": warning: the interval [" << alpha << ", " << beta
     << "] contains no part of the data (0 4-simplices); the result is empty\n";
  std::cerr << os.str();
}

}  // namespace tviv::cli
