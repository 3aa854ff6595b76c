#pragma once
// Opening an input file with the error messages every reader shares.
#include <filesystem>
#include <fstream>

#include "formats/status.hpp"

namespace texgrid::formats {

/// Opens `path` for binary reading: "PATH: no such file", "PATH: is a directory", "PATH: cannot open".
Result<std::ifstream> open_input_file(const std::filesystem::path& path);

}  // namespace texgrid::formats
