#pragma once
// Shared pieces of the tviv command: every subcommand registers itself with register_<name>,
// adds the common options, and returns its exit code from its run function. Bad input is thrown
// as tviv::InputError; main prints it as one line and exits 2.
#include <CLI/CLI.hpp>

#include "tviv/core/error.hpp"

#include <exception>
#include <functional>
#include <new>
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

// --kernel, one vocabulary for `tviv project` (the classifier's orientation predicates) and
// `tviv table` (the convex hulls): the same three choices in both.
//   filtered  exact predicates behind a floating-point filter, double constructions (the
//             default; for the tables CGAL's Epick)
//   exact     exact predicates and exact constructions, rounded once (CGAL's Epeck)
//   naive     plain double arithmetic: a baseline that can be wrong on degenerate input
// CGAL's names epick and epeck are accepted for the first two.
inline const std::vector<std::string> kKernelNames{"filtered", "exact", "naive", "epick", "epeck"};
inline constexpr const char* kKernelHelp =
    "filtered (default: exact predicates behind a floating-point filter; CGAL Epick), exact "
    "(exact predicates and constructions; CGAL Epeck) or naive (plain doubles, can be wrong); "
    "epick and epeck are accepted";
// The name of the three above that `name` stands for ("epick" -> "filtered").
inline std::string canonical_kernel(const std::string& name) {
  if (name == "epick") return "filtered";
  if (name == "epeck") return "exact";
  return name;
}

// Exit codes: 0 success, 1 a validation or check failed, 2 bad input or usage.
inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1;
inline constexpr int kExitBadInput = 2;

// The exit code and the one error line for an exception that ended a command (or a rank's share
// of one): bad input and exhausted memory 2, anything else 3 ("internal error").
struct Failure {
  int code = kExitOk;
  std::string line;
};
inline Failure failure_of(std::exception_ptr error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    return {kExitBadInput, std::string("tviv: ") + e.what()};
  } catch (const std::bad_alloc&) {
    return {kExitBadInput, "tviv: out of memory"};
  } catch (const std::exception& e) {
    return {3, std::string("tviv: internal error: ") + e.what()};
  }
}

}  // namespace tviv::cli
