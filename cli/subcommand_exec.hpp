#pragma once
// How the `texgrid` front hands a subcommand to its own executable, and how a stage run by the
// pipeline runner finds the front again.
#include <filesystem>
#include <string_view>

#include "cli/command_table.hpp"

namespace texgrid::cli {

/// The subcommand that argv names when it runs outside the front: the first argument that is not
/// an option (global options are flags), if it is such a subcommand; nullptr otherwise. Its
/// program has the same top-level options, so `texgrid --help build` prints build's help there.
const CommandInfo* subcommand_to_exec(int argc, char** argv);

/// Replaces this process with libexec/texgrid/texgrid-NAME (beside the front: TEXGRID_LIBEXEC_RELATIVE
/// from its folder), argv unchanged. Returns only on failure: logs why and returns exit code 3.
int exec_subcommand(std::string_view name, int argc, char** argv);

/// Replaces this subcommand program with texgrid-NAME beside it (libexec/texgrid/), with this
/// process's argv unchanged (a subcommand whose modes need other libraries hands them on).
/// Returns only on failure: logs why and returns exit code 3.
int exec_sibling_program(std::string_view name);

/// The `texgrid` front program: $TEXGRID_EXECUTABLE (set by the front before exec), else this process.
std::filesystem::path front_executable();

}  // namespace texgrid::cli
