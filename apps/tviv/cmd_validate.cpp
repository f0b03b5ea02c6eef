// tviv validate: extraction plus every consistency check (facets, exact orientations, the
// closed-form volume where the field has one, slices at t1 and t2 against the 3D interval table,
// TetGen on the surface boundaries), run pair by pair as the volume is extracted; exit 1 if any
// fails. With --volume FILE it checks that volume file against the data instead, extracting
// nothing of its own but the reference (cmd_validate_volume.cpp).
#include <nlohmann/json.hpp>

#include <chrono>
#include <iostream>
#include <optional>

#include "cli.hpp"
#include "distributed.hpp"
#include "extraction.hpp"
#include "series_arg.hpp"
#include "tviv/core/error.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/validate/consistency.hpp"

namespace tviv::cli {

// cmd_validate_volume.cpp: --volume FILE, a volume another program may have made.
int run_validate_volume(const ExtractArgs& a, const std::string& volume, double volume_tolerance,
                        bool json, bool quiet);
// cmd_validate_mutations.cpp: --mutations, the mutation catalog's matrix on built-in inputs.
std::function<bool()> add_mutations_option(CLI::App* sub);
int run_validate_mutations(bool json);

namespace {

int run_validate(const ExtractArgs& a, Context& ctx, bool json, bool stats) {
  const auto t0 = std::chrono::steady_clock::now();
  // Streamed: every check runs pair by pair (StreamingConsistency), so a long series costs the
  // memory of a few step pairs; the report is the one the whole volume would give.
  ConsistencyReport r;
  const auto xp = run_validation_streaming(a, r);
  const Extraction& x = *xp;
  const TimeSeries& series = extraction_series(x);
  warn_if_empty_volume("validate", r.simplices, extraction_alpha(a), extraction_beta(a));
  print_series_warnings("validate", series, ctx.common.quiet);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (json) {
    nlohmann::json report = {{"command", "validate"},
                             {"alpha", extraction_alpha(a)},
                             {"beta", extraction_beta(a)},
                             {"stats", stats_json(x)},
                             {"validation", report_json(r)},
                             {"seconds", seconds},
                             {"warnings", series.warnings()}};
    add_run_json(report, a);
    std::cout << report.dump(2) << "\n";
  } else {
    std::cout << r.summary();
    if (stats) print_stats(std::cout, x);
    std::cout << (r.passed() ? "PASS" : "FAIL") << ": " << r.simplices
              << " 4-simplices over " << series.step_count() << " steps\n";
  }
  return r.passed() ? kExitOk : kExitCheckFailed;
}

}  // namespace

void register_validate(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand(
      "validate", "extract the 4D interval volume and run every consistency check (exit 1 on failure)");
  const std::shared_ptr<ExtractArgs> a = add_extract_options(sub);
  auto json = std::make_shared<bool>(false);
  auto stats = std::make_shared<bool>(false);
  sub->add_flag("--json", *json, "print the report as JSON on standard output");
  sub->add_flag("--stats", *stats, "also print the extraction's counts and times");
  auto volume = std::make_shared<std::string>();
  sub->add_option("--volume", *volume,
                  "check this volume file instead of extracting: a .tv4, or a tetrahedral "
                  ".vtu/.vtk (one step: the one --data/--steps give) against the data");
  auto volume_tolerance = std::make_shared<double>(0.0);
  sub->add_option("--volume-tolerance", *volume_tolerance,
                  "--volume: accept this relative volume difference from tviv's (another program's "
                  "cell tables; default 0: rounding only)");
  const auto mutations = add_mutations_option(sub);
  ctx.add(sub, [=, &ctx] {
    if (mutations() || !volume->empty()) only_root_from_here(ctx);  // not distributed
    if (mutations()) return run_validate_mutations(*json);
    resolve_interval(sub, a->alpha, a->beta, a->interval);
    if (!volume->empty())
      return run_validate_volume(*a, *volume, *volume_tolerance, *json, ctx.common.quiet);
    a->progress = !ctx.common.quiet;
    set_up_runs(*a, ctx);
    return run_validate(*a, ctx, *json, *stats);
  });
}

}  // namespace tviv::cli
