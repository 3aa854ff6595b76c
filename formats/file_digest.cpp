#include "formats/file_digest.hpp"

#include <fmt/format.h>

#include <fstream>
#include <vector>

namespace texgrid::formats {

Result<std::uint64_t> fnv1a64_of_file(const std::filesystem::path& path, std::uint64_t seed) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return BadInput(fmt::format("{}: cannot open for hashing", path.string()));
  std::vector<char> buffer(1 << 16);
  std::uint64_t h = seed;
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    h = fnv1a64(std::string_view(buffer.data(), static_cast<std::size_t>(in.gcount())), h);
  }
  if (in.bad()) return BadInput(fmt::format("{}: read error while hashing", path.string()));
  return h;
}

std::string digest_hex(std::uint64_t digest) { return fmt::format("{:016x}", digest); }

}  // namespace texgrid::formats
