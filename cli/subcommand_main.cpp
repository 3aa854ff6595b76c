// One heavy subcommand as its own program (libexec/texgrid/texgrid-NAME), run by the `texgrid`
// front with the user's argv unchanged. TEXGRID_COMMAND_ADDER names the subcommand's adder.
#include <vector>

#include "cli/app.hpp"
#include "cli/command.hpp"

int main(int argc, char** argv) {
  using namespace texgrid::cli;
  return run_guarded([&] {
    CLI::App app;
    GlobalOptions global;
    configure_app(app, global);
    const std::vector<Command> commands = {TEXGRID_COMMAND_ADDER(app, global)};
    return parse_and_run(app, global, commands, argc, argv);
  });
}
