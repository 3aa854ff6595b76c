#pragma once
// PCD point clouds (PCL's format, v0.7 and the older 0.6 headers): DATA ascii, binary and
// binary_compressed (LZF). Fields x y z, rgb/rgba (packed as float or uint32), normal_x..z,
// intensity; other fields (`_` padding, COUNT > 1 descriptors) are skipped.
#include <filesystem>
#include <istream>
#include <ostream>
#include <string>

#include "formats/cloud_io.hpp"

namespace texgrid::formats {

enum class PcdEncoding { kAscii, kBinary, kBinaryCompressed };

struct PcdWriteOptions {
  PcdEncoding encoding = PcdEncoding::kBinary;  ///< kAscii or kBinary (compressed is read-only)
};

/// Reads a PCD cloud from `in`, streaming ascii and binary bodies (a binary_compressed body is one
/// LZF block and is decompressed whole, after its sizes are checked against the file).
/// Organized clouds keep WIDTH/HEIGHT in `info`; their NaN points are dropped and counted.
/// Errors name `source` and the header line, the data line or the byte offset, and the field.
Result<CloudRead> read_pcd(std::istream& in, const std::string& source, const ProgressFn& progress = {});
Result<CloudRead> read_pcd(const std::filesystem::path& path, const ProgressFn& progress = {});

/// Writes x y z [normal_x normal_y normal_z] [rgba as uint32, alpha 255] [intensity], unorganized.
Status write_pcd(std::ostream& out, const ColorCloud& cloud, const PcdWriteOptions& options = {},
                 const ProgressFn& progress = {});
/// Writes through `write_file_atomic`.
Status write_pcd(const std::filesystem::path& path, const ColorCloud& cloud, const PcdWriteOptions& options = {},
                 const ProgressFn& progress = {});

}  // namespace texgrid::formats
