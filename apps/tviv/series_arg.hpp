#pragma once
// The --data SERIES argument shared by every command that reads a time series, and --steps i:j.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/core/time_series.hpp"

namespace tviv::cli {

struct SeriesArgs {
  std::vector<std::string> data;  // files, a .pvd/.csv, "GRID+Q", or a synthetic name
  std::string array;              // scalar array name (or NAME:component)
  std::string steps;              // "i:j" (1-based, inclusive) or ""
  std::vector<double> times;      // times for a list of files
  bool allow_nonfinite = false;
  SyntheticOptions synthetic;
  // A single steady field made time-varying by a known transformation (core/derived_series.hpp):
  std::vector<std::string> variables_as_steps;  // arrays of one file taken as steps 0, 1, ...
  int scale_steps = 0;                           // f_k = f * (1 + scale * k), k < scale_steps
  double scale = 0.0;
  std::string resample_tetgen;       // "box" or "sphere": sample a regular series on a TetGen mesh
  double resample_max_volume = 0.0005;
};

// Adds --data, --array, --steps, --times, --allow-nonfinite, --synth-steps, --synth-dims,
// --variables-as-steps, --scale-steps, --scale.
void add_series_options(CLI::App* sub, SeriesArgs& args, bool data_required = true);

// Opens the series (synthetic when --data names a synthetic field, or "synthetic:NAME") and
// applies --steps. Throws InputError on bad input.
TimeSeries open_series_arg(const SeriesArgs& args);

// The interval alpha <= f <= beta, named alike in every command (extract, validate, project,
// render): --alpha A --beta B, or --interval A,B (also "A B"). CLI11 requires neither form;
// resolve_interval decides.
void add_interval_options(CLI::App* sub, double& alpha, double& beta, std::vector<double>& interval);

// Puts --interval into alpha and beta. InputError when both forms are given, when one of --alpha
// and --beta is missing, or (when `required`) when neither form is; returns whether an interval
// was given.
bool resolve_interval(const CLI::App* sub, double& alpha, double& beta,
                      const std::vector<double>& interval, bool required = true);

// The reader's warnings about the series (TimeSeries::warnings: cells skipped or split, a
// WholeExtent beyond the piece, PLOT3D trailing bytes, CSV paths found by file name), one line
// each on standard error as "tviv COMMAND: warning: ...", once per series; none under --quiet
// (the --json reports list them as "warnings" either way).
void print_series_warnings(const std::string& command, const TimeSeries& series, bool quiet);

// Checks alpha <= beta and both finite; InputError otherwise.
void check_interval(double alpha, double beta);

// An interval that meets no part of the data is not an error: a researcher sweeping intervals
// over a series wants an (empty) result for each, and the exit code of a script that asks for a
// vanished feature should not say "bad input". It gets one warning line on standard error (also
// under --quiet, which silences progress and summaries, not warnings) and exit 0. Prints
// "tviv COMMAND: warning: ..." when `simplices` is 0.
void warn_if_empty_volume(const std::string& command, std::uint64_t simplices, double alpha,
                          double beta);

}  // namespace tviv::cli
