// tviv validate --mutations: the mutation catalog (validate/mutations.hpp) run through every
// validator on built-in inputs; prints the matrix "mutation x validator -> caught" and exits 1
// if a mutation is caught by no validator, a validator catches none (without a documented
// reason) or a validator fails a correct input.
#include <iostream>
#include <memory>
#include <vector>

#include "cli.hpp"
#include "tviv/validate/mutations.hpp"

namespace tviv::cli {

// Adds --mutations to `sub` (call after its other options). The options `sub` requires are
// required only without --mutations, which reads no data: that check moves to the end of
// parsing, with CLI11's own message.
std::function<bool()> add_mutations_option(CLI::App* sub) {
  auto on = std::make_shared<bool>(false);
  CLI::Option* flag = sub->add_flag("--mutations", *on,
                                    "run the mutation catalog (built-in inputs, every validator) and print "
                            "the matrix mutation x validator; exit 1 if a mutation goes uncaught");
  std::vector<CLI::Option*> required;
  for (CLI::Option* o : sub->get_options())
    if (o->get_required()) {
      o->required(false);
      o->description(o->get_description() + " (required without --mutations)");
      required.push_back(o);
    }
  // The interval is not a required option (--alpha/--beta or --interval: resolve_interval
  // requires one form) but is extraction input all the same.
  std::vector<CLI::Option*> interval;
  for (const char* name : {"--alpha", "--beta", "--interval"})
    if (CLI::Option* o = sub->get_option_no_throw(name)) interval.push_back(o);
  sub->parse_complete_callback([flag, required, interval] {
    for (CLI::Option* o : required) {
      if (flag->count() && o->count()) throw CLI::ExcludesError(flag->get_name(), o->get_name());
      if (!flag->count() && !o->count()) throw CLI::RequiredError(o->get_name());
    }
    for (CLI::Option* o : interval)
      if (flag->count() && o->count()) throw CLI::ExcludesError(flag->get_name(), o->get_name());
  });
  return [on] { return *on; };
}

int run_validate_mutations(bool json) {
  const MutationMatrix m = run_mutation_matrix();
  if (json) {
    std::cout << mutation_matrix_json(m) << "\n";
  } else {
    std::cout << mutation_matrix_text(m);
    std::cout << (m.passed() ? "PASS" : "FAIL") << ": " << m.mutations.size() << " mutations, "
              << m.validators.size() << " validators (" << m.seconds << " s)\n";
  }
  return m.passed() ? kExitOk : kExitCheckFailed;
}

}  // namespace tviv::cli
