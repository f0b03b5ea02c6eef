// tviv stress: the projection degeneracy stress suite. Every family (built-in and through
// extraction) is classified by every kernel, decomposed, and checked by every thickness
// validator; exits 1 if any family fails.
#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <iostream>

#include "cli.hpp"
#include "tviv/core/error.hpp"
#include "tviv/validate/stress.hpp"

namespace tviv::cli {
namespace {

struct StressArgs {
  int scale = 1;
  std::uint64_t seed = 1;
  bool json = false;
  std::string family;  // only families whose name contains this
  bool no_exact = false;
  int fibre_samples = 1000;
};

int run_stress(const StressArgs& a, const CommonOptions& common) {
  std::vector<StressCase> cases = make_stress_cases(a.seed, a.scale);
  for (auto& c : make_extraction_stress_cases(a.seed, a.scale)) cases.push_back(std::move(c));
  StressRunOptions ro;
  ro.exact_constructions = !a.no_exact;
  ro.fibre_samples = a.fibre_samples;
  ro.seed = a.seed;
  nlohmann::json families = nlohmann::json::array();
  bool all = true;
  std::size_t run = 0;
  if (!a.json)
    std::cout << std::left << std::setw(30) << "family" << std::right << std::setw(9)
              << "simplices" << std::setw(8) << "tets" << "  classes flat/1/2/3a/3b/4/5"
              << "   shortcut naive-diff  verdict\n";
  for (const auto& c : cases) {
    if (!a.family.empty() && c.family.find(a.family) == std::string::npos) continue;
    ++run;
    const StressResult r = run_stress_case(c, ro);
    all = all && r.passed;
    nlohmann::json hist = nlohmann::json::object();
    for (int k = 0; k < kProjectionClassCount; ++k)
      hist[std::string(projection_class_name(static_cast<ProjectionClass>(k)))] = r.class_count[k];
    nlohmann::json reps = nlohmann::json::array();
    for (const auto& rep : r.reports)
      reps.push_back(to_json(rep));
    families.push_back({{"family", r.family},
                        {"direction", c.options.direction},
                        {"simplices", r.simplices},
                        {"tets", r.tets},
                        {"class_histogram", hist},
                        {"shortcut_decided", r.shortcut_decided},
                        {"shortcut_differences", r.shortcut_differences},
                        {"exact_differences", r.exact_differences},
                        {"naive_differences", r.naive_differences},
                        {"max_dt_error", r.max_dt_error},
                        {"max_dt_relative_error", r.max_dt_relative_error},
                        {"constant_cells", c.constant_cells.size()},
                        {"table1_fails_constant", r.table1_fails_constant},
                        {"validators", reps},
                        {"passed", r.passed}});
    if (!a.json) {
      std::cout << std::left << std::setw(30) << r.family << std::right << std::setw(9)
                << r.simplices << std::setw(8) << r.tets << "  ";
      for (int k = 0; k < kProjectionClassCount; ++k) std::cout << (k ? "/" : "") << r.class_count[k];
      std::cout << "   " << r.shortcut_decided << " " << r.naive_differences << "  "
                << (r.passed ? "pass" : "FAIL") << "\n";
    }
    if (!r.passed && !common.quiet)
      for (const auto& rep : r.reports)
        if (!rep.passed)
          std::cerr << "tviv stress: " << r.family << ": " << rep.name << " failed: "
                    << rep.worst << "\n";
  }
  if (run == 0) throw InputError("", "--family", "no stress family matches '" + a.family + "'");
  if (a.json)
    std::cout << nlohmann::json{{"families", families}, {"passed", all}}.dump(2) << "\n";
  else
    std::cout << (all ? "all families pass\n" : "SOME FAMILIES FAIL\n");
  return all ? kExitOk : kExitCheckFailed;
}

}  // namespace

void register_stress(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<StressArgs>();
  CLI::App* sub = app.add_subcommand(
      "stress", "projection degeneracy stress suite: every family through every validator");
  // A range rather than CLI::PositiveNumber, whose message prints DBL_MAX in full.
  sub->add_option("--scale", a->scale, "family sizes (1 = quick)")->check(CLI::Range(1, 1000));
  sub->add_option("--seed", a->seed, "random seed of the generated families");
  sub->add_option("--family", a->family, "run only families whose name contains this");
  sub->add_flag("--json", a->json, "print the report as JSON");
  sub->add_flag("--no-exact", a->no_exact, "skip the (slow) exact-constructions classifier");
  sub->add_option("--fibre-samples", a->fibre_samples, "random points per family for the fibre check")
      ->check(CLI::NonNegativeNumber);
  ctx.add(sub, [a, &ctx] { return run_stress(*a, ctx.common); });
}

}  // namespace tviv::cli
