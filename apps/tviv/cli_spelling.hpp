#pragma once
// Unknown and misspelled names on the command line, reported before anything else. CLI11 checks
// required options before it looks at the arguments it did not expect, so `tviv extract --alhpa
// 1 ...` said "--alpha is required", hiding the typo; main asks this first.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace tviv::cli {

// The candidate closest to `typed` by edit distance (insertions, deletions, substitutions and
// swaps of two neighbours count one each), when it is close enough to be a typo (at most one edit
// per three characters, at least one), or the one candidate that starts with `typed`.
std::optional<std::string> closest_name(const std::string& typed,
                                        const std::vector<std::string>& candidates);

// One error line ("tviv extract: unknown option --alhpa (did you mean --alpha?)") for the first
// long option (--name or --name=value) in argv that neither the subcommand it follows nor any
// parent knows, or "" when every one is known. Subcommands are followed as CLI11 does (a word
// naming a subcommand of the current command); scanning stops at "--".
std::string unknown_option_message(CLI::App& app, int argc, const char* const* argv);

// "unknown command 'extrct' (did you mean extract?)", or "" when `word` names a subcommand of app.
std::string unknown_command_message(const CLI::App& app, const std::string& word);

}  // namespace tviv::cli
