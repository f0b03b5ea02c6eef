#pragma once
// Shared pieces of the tviv command: every subcommand registers itself with register_<name>,
// adds the common options, and returns its exit code from its run function. Bad input is thrown
// as tviv::InputError; main prints it as one line and exits 2.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace tviv::cli {

class World;  // distributed.hpp

struct CommonOptions {
  int threads = 0;  // 0 = all cores
  bool quiet = false;
};

struct Context {
  CommonOptions common;
  // The MPI ranks of the run (distributed.hpp); one process when not launched by mpirun.
  const World* world = nullptr;
  // (subcommand, run) pairs; main runs the one the user chose, after setting up threads.
  std::vector<std::pair<CLI::App*, std::function<int()>>> commands;

  // Adds --threads and --quiet to `sub` and records `run` for it.
  void add(CLI::App* sub, std::function<int()> run) {
    sub->add_option("--threads", common.threads, "worker threads (default: all cores)")
        ->check(CLI::Range(0, 4096));
    sub->add_flag("--quiet", common.quiet, "no progress or summary on standard error");
    commands.emplace_back(sub, std::move(run));
  }
};

// Exit codes: 0 success, 1 a validation or check failed, 2 bad input or usage.
inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1;
inline constexpr int kExitBadInput = 2;

}  // namespace tviv::cli
