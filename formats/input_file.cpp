#include "formats/input_file.hpp"

#include <fmt/format.h>

namespace texgrid::formats {

Result<std::ifstream> open_input_file(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) return BadInput(fmt::format("{}: no such file", path.string()));
  if (std::filesystem::is_directory(status)) return BadInput(fmt::format("{}: is a directory", path.string()));
  std::ifstream in(path, std::ios::binary);
  if (!in) return BadInput(fmt::format("{}: cannot open for reading", path.string()));
  return in;
}

}  // namespace texgrid::formats
