#pragma once
// ASCII XYZ / XYZRGB / PTS clouds (Leica, Riegl and CloudCompare exports): one point per line,
// `x y z`, `x y z intensity`, `x y z r g b` or `x y z intensity r g b`, comma or space separated;
// an optional first line holding just the point count (PTS); `//` and `#` lines are comments.
#include <filesystem>
#include <istream>
#include <ostream>
#include <string>

#include "formats/cloud_io.hpp"

namespace texgrid::formats {

struct XyzWriteOptions {
  bool intensity = false;  ///< write `x y z intensity [r g b]` when the cloud has intensity
};

/// Reads line by line; the column layout comes from the first data line (3, 4, 6 or 7 columns) and
/// every later line must match it. Errors name `source` and the line (and column).
/// A count line that disagrees with the number of points is an error.
Result<CloudRead> read_xyz(std::istream& in, const std::string& source, const ProgressFn& progress = {});
Result<CloudRead> read_xyz(const std::filesystem::path& path, const ProgressFn& progress = {});

/// Writes `x y z r g b` per line (`x y z` without colors), shortest round-trip floats.
Status write_xyz(std::ostream& out, const ColorCloud& cloud, const XyzWriteOptions& options = {},
                 const ProgressFn& progress = {});
/// Writes through `write_file_atomic`.
Status write_xyz(const std::filesystem::path& path, const ColorCloud& cloud, const XyzWriteOptions& options = {},
                 const ProgressFn& progress = {});

}  // namespace texgrid::formats
