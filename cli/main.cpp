// texgrid: colored 3D scans -> registered poses -> textured occupancy grid -> floor maps, meshes
// -> localization. Logs go to stderr, results to files or stdout.
//
// This front program only parses the command line: it runs `--help`, `--version` and the light
// subcommands (command_table.cpp) itself, and replaces itself (execv, argv unchanged) with the
// subcommand's own executable for the rest, so a quick question never loads PCL, OpenVDB or Embree.
#include <map>
#include <string_view>
#include <vector>

#include "cli/app.hpp"
#include "cli/command_table.hpp"
#include "cli/subcommand_exec.hpp"

namespace texgrid::cli {
namespace {

using Adder = Command (*)(CLI::App&, const GlobalOptions&);

int run_front(int argc, char** argv) {
  CLI::App app;
  GlobalOptions global;
  configure_app(app, global);
  const std::map<std::string_view, Adder> front_adders = {{"info", add_info_command}};
  std::vector<Command> commands;
  for (const auto& info : command_table()) {
    if (info.in_front) {
      commands.push_back(front_adders.at(info.name)(app, global));
      continue;
    }
    // Listed for the top-level help; should one be parsed here after all, its executable runs it.
    auto* sub = app.add_subcommand(std::string(info.name), std::string(info.description));
    sub->allow_extras();
    commands.push_back({sub, [name = info.name, argc, argv] { return exec_subcommand(name, argc, argv); }});
  }
  return parse_and_run(app, global, commands, argc, argv);
}

}  // namespace
}  // namespace texgrid::cli

int main(int argc, char** argv) {
  using namespace texgrid::cli;
  if (const CommandInfo* command = subcommand_to_exec(argc, argv)) return exec_subcommand(command->name, argc, argv);
  return run_guarded([&] { return run_front(argc, argv); });
}
