#pragma once
// Small helpers shared by the poses tests: a temp folder removed at the end, text files in it.
#include <filesystem>
#include <fstream>
#include <string>

#include "testing/temp_dir.hpp"

namespace texgrid::testing {

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace texgrid::testing
