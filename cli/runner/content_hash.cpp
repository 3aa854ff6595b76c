#include "cli/runner/content_hash.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

#include "formats/file_digest.hpp"

namespace texgrid::pipeline {
namespace fs = std::filesystem;

namespace {

using formats::fnv1a64;

Result<std::uint64_t> hash_file(const fs::path& path, std::uint64_t seed) { return formats::fnv1a64_of_file(path, seed); }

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
    return formats::digest_hex(*h);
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
  return formats::digest_hex(h);
}

}  // namespace texgrid::pipeline
