// tviv synth NAME -o OUT.pvd: writes a synthetic time series (a .pvd with one file per step).
#include <iomanip>
#include <iostream>

#include "cli.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"

namespace tviv::cli {

void register_synth(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("synth", "write a synthetic time-varying field as a .pvd series");
  struct Args {
    std::string name, out;
    bool list = false;
    SyntheticOptions options;
  };
  auto args = std::make_shared<Args>();
  sub->add_option("NAME", args->name, "synthetic field (see --list)");
  sub->add_option("-o,--output", args->out, "output .pvd (step files are written beside it)");
  sub->add_flag("--list", args->list, "list the synthetic fields");
  sub->add_option("--steps", args->options.steps, "number of time steps")->check(CLI::PositiveNumber);
  sub->add_option("--dims", args->options.dims, "nodes per axis nx,ny,nz (structured fields)")->delimiter(',');
  sub->add_option("--t0", args->options.t0, "time of the first step");
  sub->add_option("--time-step", args->options.time_step, "time between steps");
  sub->add_option("--linear", args->options.linear, "linear field coefficients a,b,c,d")->delimiter(',');
  sub->add_option("--plate-value", args->options.plate_value, "constant-plate value");
  sub->add_option("--tet-max-volume", args->options.tet_max_volume, "TetGen volume bound");
  sub->add_option("--seed", args->options.seed, "blob placement seed");
  ctx.add(sub, [args, &ctx] {
    if (args->list || args->name.empty()) {
      for (const SyntheticInfo& s : synthetic_fields())
        std::cout << std::left << std::setw(18) << s.name << s.description << " (try ["
                  << s.suggested_interval[0] << ", " << s.suggested_interval[1] << "])\n";
      return args->list ? kExitOk : kExitBadInput;
    }
    if (args->out.empty()) throw InputError("", "-o", "an output .pvd is required");
    const TimeSeries series = make_synthetic_series(args->name, args->options);
    const auto files = write_series(args->out, series);
    if (!ctx.common.quiet)
      std::cerr << "tviv: wrote " << args->out << " (" << files.size() << " steps)\n";
    return kExitOk;
  });
}

}  // namespace tviv::cli
