#pragma once
// What every texgrid program shares: the top-level app (description, -q/-v/--version, one
// subcommand), parsing and logging set-up, and the last-resort exception guard.
#include <functional>
#include <vector>

#include "cli/command.hpp"

namespace texgrid::cli {

/// The `texgrid` app before any subcommand is added.
void configure_app(CLI::App& app, GlobalOptions& global);

/// Parses argv (printing help, version or the parse error), sets up stderr logging and runs the
/// parsed command. Returns the process exit code.
int parse_and_run(CLI::App& app, const GlobalOptions& global, const std::vector<Command>& commands, int argc,
                  char** argv);

/// Runs `body`; an exception escaping it is logged as an internal error (exit code 3), never a crash.
int run_guarded(const std::function<int()>& body);

}  // namespace texgrid::cli
