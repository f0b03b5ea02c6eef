// tviv convert IN OUT: between the formats tviv reads and writes (see core/io.hpp).
#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"

namespace tviv::cli {

void register_convert(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("convert", "convert a data file or series to .vti/.vts/.vtu/.pvd");
  struct Args {
    std::string in, out, array;
  };
  auto args = std::make_shared<Args>();
  sub->add_option("IN", args->in, "input: a data file, GRID+Q, .pvd or .csv series")->required();
  sub->add_option("OUT", args->out, "output: .vti, .vts, .vtu, or .pvd for a series")->required();
  sub->add_option("--array", args->array, "only this point array (series: the scalar array)");
  ctx.add(sub, [args, &ctx] {
    const std::filesystem::path out(args->out);
    if (out.extension() == ".pvd") {
      SeriesOptions options;
      options.array = args->array;
      const auto files = write_series(out, open_series({args->in}, options));
      if (!ctx.common.quiet)
        std::cerr << "tviv: wrote " << out.string() << " and " << files.size() << " step files\n";
      return kExitOk;
    }
    Dataset data = read_dataset(args->in);
    if (!args->array.empty()) {
      std::vector<double> v = select_scalar(data, args->array, args->in);
      data.point_arrays = {DataArray{args->array, 1, std::move(v)}};
    }
    for (const DataArray& a : data.point_arrays) check_finite(a.values, args->in, a.name);
    write_dataset(out, data);
    if (!ctx.common.quiet) std::cerr << "tviv: wrote " << out.string() << "\n";
    return kExitOk;
  });
}

}  // namespace tviv::cli
