#pragma once
// How subcommands plug into the `texgrid` executable: each cli/<name>_command.cpp adds its CLI11
// subcommand and returns the function that runs it after parsing. No algorithms live in cli/.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "formats/status.hpp"

namespace texgrid::cli {

/// Options shared by every subcommand, filled in by parsing before any command runs.
struct GlobalOptions {
  bool quiet = false;    ///< no progress output, warnings and errors only
  bool verbose = false;  ///< debug logs
};

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;  ///< returns the process exit code (design.md)
};

/// Logs the error on stderr and returns its exit code.
int report(const Error& error);
inline int report(const Status& status) { return status.ok() ? 0 : report(status.error()); }

// One adder per subcommand (alphabetical). Each lives in cli/<name>_command.cpp; cli/subcommand_main.cpp
// calls the one its program runs (TEXGRID_COMMAND_ADDER).
Command add_build_command(CLI::App& app, const GlobalOptions& global);
Command add_calibrate_motion_command(CLI::App& app, const GlobalOptions& global);
Command add_convert_command(CLI::App& app, const GlobalOptions& global);
Command add_demo_command(CLI::App& app, const GlobalOptions& global);
Command add_disagreement_command(CLI::App& app, const GlobalOptions& global);
Command add_eval_command(CLI::App& app, const GlobalOptions& global);
Command add_floor_command(CLI::App& app, const GlobalOptions& global);
Command add_floorline_command(CLI::App& app, const GlobalOptions& global);
Command add_info_command(CLI::App& app, const GlobalOptions& global);
Command add_ingest_command(CLI::App& app, const GlobalOptions& global);
Command add_localize_command(CLI::App& app, const GlobalOptions& global);
Command add_merge_command(CLI::App& app, const GlobalOptions& global);
Command add_mesh_command(CLI::App& app, const GlobalOptions& global);
Command add_plot_command(CLI::App& app, const GlobalOptions& global);
Command add_register_command(CLI::App& app, const GlobalOptions& global);
Command add_render_command(CLI::App& app, const GlobalOptions& global);
Command add_run_command(CLI::App& app, const GlobalOptions& global);
Command add_simulate_command(CLI::App& app, const GlobalOptions& global);

}  // namespace texgrid::cli
