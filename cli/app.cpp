#include "cli/app.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <exception>
#include <string>

namespace texgrid::cli {

int report(const Error& error) {
  spdlog::error("{}", error.message);
  return static_cast<int>(error.code);
}

void configure_app(CLI::App& app, GlobalOptions& global) {
  app.description("texgrid: textured occupancy grids from colored scans, and localization in them");
  app.require_subcommand(1);
  app.fallthrough();  // global flags may follow the subcommand
  app.add_flag("-q,--quiet", global.quiet, "Only warnings and errors on stderr; no progress");
  app.add_flag("-v,--verbose", global.verbose, "Debug logs on stderr");
  app.set_version_flag("--version", std::string(TEXGRID_VERSION));
}

int parse_and_run(CLI::App& app, const GlobalOptions& global, const std::vector<Command>& commands, int argc,
                  char** argv) {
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

int run_guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    // Programmer errors and library exceptions must not crash the process without a word.
    spdlog::critical("internal error: {}", e.what());
    return static_cast<int>(ErrorCode::kStageFailed);
  }
}

}  // namespace texgrid::cli
