// texgrid: colored 3D scans -> registered poses -> textured occupancy grid -> floor maps, meshes
// -> localization. Logs go to stderr, results to files or stdout.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <exception>
#include <vector>

#include "cli/command.hpp"

namespace texgrid::cli {

int report(const Error& error) {
  spdlog::error("{}", error.message);
  return static_cast<int>(error.code);
}

namespace {

int run_main(int argc, char** argv) {
  CLI::App app{"texgrid: textured occupancy grids from colored scans, and localization in them"};
  app.require_subcommand(1);
  app.fallthrough();  // global flags may follow the subcommand
  GlobalOptions global;
  app.add_flag("-q,--quiet", global.quiet, "Only warnings and errors on stderr; no progress");
  app.add_flag("-v,--verbose", global.verbose, "Debug logs on stderr");
  app.set_version_flag("--version", std::string(TEXGRID_VERSION));

  const std::vector<Command> commands = {
      add_build_command(app, global),
      add_calibrate_motion_command(app, global),
      add_convert_command(app, global),
      add_demo_command(app, global),
      add_disagreement_command(app, global),
      add_eval_command(app, global),
      add_floor_command(app, global),
      add_floorline_command(app, global),
      add_info_command(app, global),
      add_ingest_command(app, global),
      add_localize_command(app, global),
      add_mesh_command(app, global),
      add_plot_command(app, global),
      add_register_command(app, global),
      add_render_command(app, global),
      add_run_command(app, global),
      add_simulate_command(app, global),
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help or the parse error
    return code == 0 ? 0 : static_cast<int>(ErrorCode::kUsage);
  }

  spdlog::set_default_logger(spdlog::stderr_color_mt("texgrid"));
  spdlog::set_pattern("%^[%l]%$ %v");
  spdlog::set_level(global.quiet ? spdlog::level::warn
                                 : (global.verbose ? spdlog::level::debug : spdlog::level::info));

  for (const auto& command : commands) {
    if (command.app->parsed()) return command.run();
  }
  return static_cast<int>(ErrorCode::kUsage);
}

}  // namespace
}  // namespace texgrid::cli

int main(int argc, char** argv) {
  try {
    return texgrid::cli::run_main(argc, argv);
  } catch (const std::exception& e) {
    // Programmer errors and library exceptions must not crash the process without a word.
    spdlog::critical("internal error: {}", e.what());
    return static_cast<int>(texgrid::ErrorCode::kStageFailed);
  }
}
