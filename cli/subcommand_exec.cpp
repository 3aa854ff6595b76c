#include "cli/subcommand_exec.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "formats/status.hpp"

namespace texgrid::cli {
namespace fs = std::filesystem;

namespace {

constexpr const char* kFrontVariable = "TEXGRID_EXECUTABLE";

fs::path this_executable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : self;
}

}  // namespace

const CommandInfo* subcommand_to_exec(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg.empty() || arg[0] == '-') continue;
    const CommandInfo* command = find_command(arg);
    return command != nullptr && !command->in_front ? command : nullptr;
  }
  return nullptr;
}

int exec_subcommand(std::string_view name, int /*argc*/, char** argv) {
  const fs::path self = this_executable();
  const fs::path program =
      (self.parent_path() / TEXGRID_LIBEXEC_RELATIVE / ("texgrid-" + std::string(name))).lexically_normal();
  if (!self.empty()) setenv(kFrontVariable, self.c_str(), 1);
  execv(program.c_str(), argv);
  const int error = errno;
  std::fprintf(stderr, "[error] cannot run the %.*s subcommand: %s: %s (texgrid is not installed completely)\n",
               static_cast<int>(name.size()), name.data(), program.c_str(), std::strerror(error));
  return static_cast<int>(ErrorCode::kStageFailed);
}

fs::path front_executable() {
  if (const char* front = std::getenv(kFrontVariable); front != nullptr && *front != '\0') return front;
  return this_executable();
}

}  // namespace texgrid::cli
