#pragma once
// The one digest of file contents: FNV-1a 64 (Fowler, Noll, Vo). map.yaml records it per input scan;
// the pipeline runner chains it over a stage's inputs to skip unchanged stages.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "formats/status.hpp"

namespace texgrid::formats {

inline constexpr std::uint64_t kFnv1a64Offset = 0xcbf29ce484222325ULL;

/// FNV-1a 64 of bytes, continuing from `seed` (pass a previous result to chain).
constexpr std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t seed = kFnv1a64Offset) {
  std::uint64_t h = seed;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

/// FNV-1a 64 of a file's bytes continuing from `seed`; kBadInput naming the file when unreadable.
Result<std::uint64_t> fnv1a64_of_file(const std::filesystem::path& path, std::uint64_t seed = kFnv1a64Offset);

/// 16 lowercase hex digits.
std::string digest_hex(std::uint64_t digest);

}  // namespace texgrid::formats
