// tviv convert IN OUT: between the formats tviv reads and writes (see core/io.hpp): a data file
// to a data file, or a series (.pvd, .csv, .series, or one file) to a series index with one file
// per step, keeping the values and the times.
#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "series_arg.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"

namespace tviv::cli {

namespace {

struct ConvertArgs {
  std::string in, out, array, encoding, step_format;
};

bool is_series_input(const std::string& spec) {
  return is_series_index(std::filesystem::path(spec));
}

int convert_series(const ConvertArgs& a, bool quiet) {
  SeriesOptions options;
  options.array = a.array;
  const TimeSeries series = open_series({a.in}, options);
  print_series_warnings("convert", series, quiet);
  WriteOptions write;
  write.encoding = a.encoding;
  const auto files = write_series(a.out, series, a.step_format, write);
  if (!quiet)
    std::cerr << "tviv convert: wrote " << a.out << " and " << files.size() << " step files ("
              << series.step_count() << " steps, times " << series.time(0) << " to "
              << series.time(series.step_count() - 1) << ")\n";
  return kExitOk;
}

}  // namespace

void register_convert(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand(
      "convert", "convert a data file (.vti .vts .vtu .vtk .nrrd .nhdr) or a series (.pvd .csv .series)");
  auto args = std::make_shared<ConvertArgs>();
  sub->add_option("IN", args->in, "input: a data file, GRID+Q, or a .pvd, .csv or .series series")
      ->required();
  sub->add_option("OUT", args->out,
                  "output: .vti, .vts, .vtu, .vtk, .nrrd, .nhdr; or a .pvd, .csv or .series "
                  "index (one file per step beside it)")
      ->required();
  sub->add_option("--array", args->array, "only this point array (series: the scalar array)");
  sub->add_option("--encoding", args->encoding,
                  "VTK XML: zlib (default), raw, base64, ascii; .vtk: binary (default), ascii; "
                  ".nrrd/.nhdr: raw (default), gzip");
  sub->add_option("--step-format", args->step_format,
                  "series output: the step files' format (vti, vts, vtu, vtk, nrrd, nhdr; "
                  "default by grid kind: vti, vts or vtu)");
  ctx.add(sub, [args, &ctx] {
    const bool quiet = ctx.common.quiet;
    if (is_series_index(args->out)) return convert_series(*args, quiet);
    if (!args->step_format.empty())
      throw InputError(args->out, "--step-format", "applies to a series output (.pvd, .csv, .series)");
    if (is_series_input(args->in)) {
      // A one-step series is a file; more steps need an index to say their times.
      SeriesOptions options;
      options.array = args->array;
      const TimeSeries series = open_series({args->in}, options);
      if (series.step_count() > 1)
        throw InputError(args->out, "",
                         "the input is a series of " + std::to_string(series.step_count()) +
                             " steps: write it to a .pvd, .csv or .series index (one file per step)");
      print_series_warnings("convert", series, quiet);
      Dataset d;
      d.grid = series.grid();
      d.point_arrays.push_back({series.array_name(), 1, series.values(0)});
      d.time = series.time(0);
      d.has_time = true;
      write_dataset(args->out, d, WriteOptions{args->encoding});
      if (!quiet) std::cerr << "tviv convert: wrote " << args->out << "\n";
      return kExitOk;
    }
    Dataset data = read_dataset(args->in);
    if (!args->array.empty()) {
      std::vector<double> v = select_scalar(data, args->array, args->in);
      data.point_arrays = {DataArray{args->array, 1, std::move(v)}};
    }
    for (const DataArray& a : data.point_arrays) check_finite(a.values, args->in, a.name);
    if (!quiet)
      for (const std::string& w : data.warnings)
        std::cerr << "tviv convert: warning: " << args->in << ": " << w << "\n";
    const std::string ext = std::filesystem::path(args->out).extension().string();
    if ((ext == ".nrrd" || ext == ".nhdr") && !data.cell_arrays.empty()) {
      // NRRD holds node samples only; say what is left behind rather than drop it silently.
      std::string names;
      for (const DataArray& a : data.cell_arrays) names += (names.empty() ? "" : ", ") + a.name;
      if (!quiet)
        std::cerr << "tviv convert: warning: " << args->out << ": NRRD holds point samples; cell arrays not written ("
                  << names << ")\n";
    }
    write_dataset(args->out, data, WriteOptions{args->encoding});
    if (!quiet) std::cerr << "tviv convert: wrote " << args->out << "\n";
    return kExitOk;
  });
}

}  // namespace tviv::cli
