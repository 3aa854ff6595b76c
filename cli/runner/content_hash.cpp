#include "cli/runner/content_hash.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <vector>

namespace texgrid::pipeline {
namespace fs = std::filesystem;

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t seed) {
  std::uint64_t h = seed;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

namespace {

Result<std::uint64_t> hash_file(const fs::path& path, std::uint64_t seed) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return BadInput(fmt::format("{}: cannot read", path.string()));
  std::vector<char> buffer(1 << 16);
  std::uint64_t h = seed;
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    h = fnv1a64(std::string_view(buffer.data(), static_cast<std::size_t>(in.gcount())), h);
  }
  if (in.bad()) return BadInput(fmt::format("{}: read error", path.string()));
  return h;
}

bool hidden(const fs::path& relative) {
  return std::any_of(relative.begin(), relative.end(),
                     [](const fs::path& part) { return part.string().starts_with("."); });
}

}  // namespace

Result<std::string> hash_path(const fs::path& path, const std::set<std::string>& exclude) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) {
    auto h = hash_file(path, fnv1a64("file"));
    if (!h) return h.error();
    return fmt::format("{:016x}", *h);
  }
  if (!fs::is_directory(path, ec)) return BadInput(fmt::format("{}: no such file or folder", path.string()));
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(path, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const fs::path rel = fs::relative(it->path(), path);
    if (hidden(rel)) {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file() && !exclude.contains(rel.filename().string())) files.push_back(rel);
  }
  if (ec) return BadInput(fmt::format("{}: cannot list: {}", path.string(), ec.message()));
  std::sort(files.begin(), files.end());
  std::uint64_t h = fnv1a64("dir");
  for (const auto& rel : files) {
    h = fnv1a64(rel.generic_string(), h);
    auto fh = hash_file(path / rel, h);
    if (!fh) return fh.error();
    h = *fh;
  }
  return fmt::format("{:016x}", h);
}

}  // namespace texgrid::pipeline
