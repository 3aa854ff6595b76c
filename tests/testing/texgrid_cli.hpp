#pragma once
// Running the built texgrid binary the way a user does (through the shell) and reading what it wrote.
#include <filesystem>
#include <string>

namespace texgrid::testing {

/// Path of the texgrid binary this build made.
std::string texgrid_binary();

/// Exit code of a shell command; -1 when a signal ended it.
int run_shell(const std::string& command);

/// Exit code of `texgrid ARGS` (ARGS as a shell would split them), stdout to `out`, stderr to `err`
/// (both replaced); -1 when a signal ended it.
int run_texgrid(const std::string& args, const std::filesystem::path& out = "/dev/null",
                const std::filesystem::path& err = "/dev/null");

/// As run_texgrid, stdout and stderr both appended to `log`.
int run_texgrid_logged(const std::string& args, const std::filesystem::path& log);

/// The whole content of a file ("" when it cannot be read).
std::string slurp(const std::filesystem::path& path);

}  // namespace texgrid::testing
