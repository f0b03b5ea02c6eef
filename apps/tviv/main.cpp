// tviv: time-varying interval volumes, from the command line.
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "cli_spelling.hpp"
#include "distributed.hpp"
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

namespace {

// The command the user chose, run; its exit code, and the error line not yet printed (printed
// by main, or under mpirun by the one rank the final agreement picks).
int run_command(int argc, char** argv, const tviv::cli::World& world, std::string& error_line) {
  using namespace tviv::cli;
  CLI::App app{"tviv: time-varying interval volumes (compute, project, render, validate)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "tviv 0.1.0");
  Context ctx;
  ctx.world = &world;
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
      error_line = "tviv: " + line;
      return kExitBadInput;
    }
  }
  if (const std::string line = unknown_option_message(app, argc, argv); !line.empty()) {
    error_line = line;
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return world.root() ? app.exit(e) : 0;
  } catch (const CLI::CallForAllHelp& e) {
    return world.root() ? app.exit(e) : 0;
  } catch (const CLI::CallForVersion& e) {
    return world.root() ? app.exit(e) : 0;
  } catch (const CLI::ParseError& e) {
    error_line = std::string("tviv: ") + e.what() + " (see --help)";
    return kExitBadInput;
  }
  std::unique_ptr<tbb::global_control> threads;
  if (ctx.common.threads > 0)
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    ctx.common.threads);
  // Under mpirun the commands that split their work by step pairs run on every rank; any other
  // runs on rank 0 alone (the others wait for its exit code).
  static constexpr const char* kDistributed[] = {"extract", "validate", "project", "render"};
  try {
    for (auto& [sub, run] : ctx.commands) {
      if (!sub->parsed()) continue;
      const bool distributed =
          std::find(std::begin(kDistributed), std::end(kDistributed), sub->get_name()) !=
          std::end(kDistributed);
      if (!distributed) only_root_from_here(ctx);
      return run();
    }
  } catch (const std::exception&) {
    const Failure f = failure_of(std::current_exception());
    error_line = f.line;
    return f.code;
  }
  error_line = "tviv: no command given (see --help)";
  return kExitBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  tviv::install_interrupt_cleanup();  // Ctrl-C mid-write leaves no temporary behind
  using namespace tviv::cli;
  const World world(&argc, &argv);  // MPI only under a launcher (distributed.hpp)
  if (!world.startup_error().empty()) {
    std::cerr << "tviv: " << world.startup_error() << "\n";
    return kExitBadInput;
  }
  std::string error_line;
  int code = kExitOk;
  try {
    code = run_command(argc, argv, world, error_line);
  } catch (const RankDone&) {
    code = kExitOk;  // this rank's share is done; rank 0's code decides
  } catch (const ReportedFailure& f) {
    if (f.agreed) return f.code;
    code = f.code;
  }
  if (!world.launched()) {
    if (!error_line.empty()) std::cerr << error_line << "\n";
    return code;
  }
  // Every rank leaves with the same code; the error line is printed once.
  return world.agree(code, error_line, true).code;
}
