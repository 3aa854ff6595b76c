#include "cli/subcommand_exec.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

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

int exec_sibling_program(std::string_view name) {
  const fs::path program = this_executable().parent_path() / ("texgrid-" + std::string(name));
  // this process's own argv, as the kernel keeps it: NUL-separated arguments
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  const std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<char*> argv;
  std::vector<std::string> args;
  for (std::size_t at = 0; at < cmdline.size();) {
    const std::size_t end = cmdline.find('\0', at);
    args.push_back(cmdline.substr(at, end == std::string::npos ? std::string::npos : end - at));
    at = end == std::string::npos ? cmdline.size() : end + 1;
  }
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(program.c_str(), argv.data());
  const int error = errno;
  std::fprintf(stderr, "[error] cannot run %s: %s (texgrid is not installed completely)\n", program.c_str(),
               std::strerror(error));
  return static_cast<int>(ErrorCode::kStageFailed);
}

fs::path front_executable() {
  if (const char* front = std::getenv(kFrontVariable); front != nullptr && *front != '\0') return front;
  return this_executable();
}

}  // namespace texgrid::cli
