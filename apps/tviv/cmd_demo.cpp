// tviv demo: the main job on the embedded default data. (Temporary: until the renderer lands it
// synthesizes a small series, writes it, reads it back and prints its summary.)
#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"

namespace tviv::cli {

void register_demo(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("demo", "run the pipeline on the embedded default data");
  auto out_dir = std::make_shared<std::string>("tviv-demo");
  sub->add_option("-o,--output", *out_dir, "output folder (created)");
  ctx.add(sub, [out_dir, &ctx] {
    std::filesystem::create_directories(*out_dir);
    const std::filesystem::path pvd = std::filesystem::path(*out_dir) / "blobs.pvd";
    write_series(pvd, make_synthetic_series("blobs"));
    const TimeSeries back = open_series({pvd.string()});
    std::cout << "wrote " << pvd.string() << ": " << back.step_count() << " steps on a "
              << grid_kind_name(grid_kind(back.grid())) << " grid of " << node_count(back.grid())
              << " nodes\n";
    (void)ctx;
    return kExitOk;
  });
}

}  // namespace tviv::cli
