#include "testing/texgrid_cli.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <iterator>

namespace texgrid::testing {
namespace {

std::string in_quotes(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

}  // namespace

std::string texgrid_binary() { return TEXGRID_BINARY; }

int run_shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int run_texgrid(const std::string& args, const std::filesystem::path& out, const std::filesystem::path& err) {
  return run_shell(in_quotes(texgrid_binary()) + " " + args + " > " + in_quotes(out) + " 2> " + in_quotes(err));
}

int run_texgrid_logged(const std::string& args, const std::filesystem::path& log) {
  return run_shell(in_quotes(texgrid_binary()) + " " + args + " >> " + in_quotes(log) + " 2>&1");
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace texgrid::testing
