#pragma once
// The bash completion script and the man page of robosolve, generated from the CLI11 application itself
// (its subcommands, options, flags, help strings and defaults), so that neither can drift from --help.
// `robosolve generate bash-completion` and `robosolve generate man` print them; CMake runs both after
// building robosolve and installs the results.
#include <iosfwd>

#include <CLI/CLI.hpp>

namespace robosolve::cli_docs {

/// Adds the hidden subcommand `generate {bash-completion,man}` to `app` and returns it.
CLI::App* addGenerateCommand(CLI::App& app);

/// With `generate` parsed: prints what it names to `out`; returns the exit status (0).
int runGenerate(const CLI::App& app, const CLI::App& generate, std::ostream& out);

/// A bash completion script: the subcommands, each one's options, enumerated values (IsMember checks)
/// and file completion (case files *.json and "-"; *.svg / *.csv for --plot / --csv).
std::string bashCompletion(const CLI::App& app);

/// A man page in roff (man(7) macros): NAME, SYNOPSIS, DESCRIPTION, OPTIONS, one subsection per
/// subcommand with its options and defaults, EXIT STATUS, FILES, EXAMPLES, SEE ALSO.
std::string manPage(const CLI::App& app, const std::string& version);

}  // namespace robosolve::cli_docs
