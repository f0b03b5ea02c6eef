// tviv: time-varying interval volumes, from the command line.
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "cli_spelling.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/interrupt_cleanup.hpp"

namespace tviv::cli {
// One line per command; each is defined in cmd_<name>.cpp.
void register_info(CLI::App& app, Context& ctx);
void register_convert(CLI::App& app, Context& ctx);
void register_synth(CLI::App& app, Context& ctx);
void register_demo(CLI::App& app, Context& ctx);
void register_project(CLI::App& app, Context& ctx);
void register_stress(CLI::App& app, Context& ctx);
void register_render(CLI::App& app, Context& ctx);
void register_extract(CLI::App& app, Context& ctx);
void register_validate(CLI::App& app, Context& ctx);
void register_table(CLI::App& app, Context& ctx);
}  // namespace tviv::cli

int main(int argc, char** argv) {
  tviv::install_interrupt_cleanup();  // Ctrl-C mid-write leaves no temporary behind
  using namespace tviv::cli;
  CLI::App app{"tviv: time-varying interval volumes (compute, project, render, validate)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "tviv 0.1.0");
  Context ctx;
  register_info(app, ctx);
  register_convert(app, ctx);
  register_synth(app, ctx);
  register_demo(app, ctx);
  register_project(app, ctx);
  register_stress(app, ctx);
  register_render(app, ctx);
  register_extract(app, ctx);
  register_validate(app, ctx);
  register_table(app, ctx);
  // Names the user typed that no command knows come first (CLI11 would report a missing
  // required option instead of the misspelled one), with the nearest name.
  if (argc > 1 && argv[1][0] != '-') {
    if (const std::string line = unknown_command_message(app, argv[1]); !line.empty()) {
      std::cerr << "tviv: " << line << "\n";
      return kExitBadInput;
    }
  }
  if (const std::string line = unknown_option_message(app, argc, argv); !line.empty()) {
    std::cerr << line << "\n";
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "tviv: " << e.what() << " (see --help)\n";
    return kExitBadInput;
  }
  std::unique_ptr<tbb::global_control> threads;
  if (ctx.common.threads > 0)
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    ctx.common.threads);
  try {
    for (auto& [sub, run] : ctx.commands)
      if (sub->parsed()) return run();
  } catch (const tviv::InputError& e) {
    std::cerr << "tviv: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "tviv: out of memory\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "tviv: internal error: " << e.what() << "\n";
    return 3;
  }
  std::cerr << "tviv: no command given (see --help)\n";
  return kExitBadInput;
}
