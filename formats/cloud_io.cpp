// read_cloud / write_cloud: the format is chosen by the file extension.
#include "formats/cloud_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "formats/pcd.hpp"
#include "formats/ply.hpp"
#include "formats/xyz.hpp"

namespace texgrid::formats {
namespace {

enum class CloudFormat { kPly, kPcd, kXyz, kUnknown };

CloudFormat format_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".ply") return CloudFormat::kPly;
  if (ext == ".pcd") return CloudFormat::kPcd;
  if (ext == ".xyz" || ext == ".txt" || ext == ".pts" || ext == ".csv") return CloudFormat::kXyz;
  return CloudFormat::kUnknown;
}

Error unknown_extension(const std::filesystem::path& path, const char* supported) {
  return BadInput(fmt::format("{}: unknown point-cloud extension '{}' (supported: {})", path.string(),
                              path.extension().string(), supported));
}

}  // namespace

Result<CloudRead> read_cloud(const std::filesystem::path& path, const ProgressFn& progress) {
  switch (format_of(path)) {
    case CloudFormat::kPly: return read_ply(path, progress);
    case CloudFormat::kPcd: return read_pcd(path, progress);
    case CloudFormat::kXyz: return read_xyz(path, progress);
    case CloudFormat::kUnknown: break;
  }
  return unknown_extension(path, ".ply .pcd .xyz .txt .pts .csv");
}

Status write_cloud(const std::filesystem::path& path, const ColorCloud& cloud, const ProgressFn& progress) {
  switch (format_of(path)) {
    case CloudFormat::kPly: return write_ply(path, cloud, {}, progress);
    case CloudFormat::kPcd: return write_pcd(path, cloud, {}, progress);
    case CloudFormat::kXyz: return write_xyz(path, cloud, {}, progress);
    case CloudFormat::kUnknown: break;
  }
  return unknown_extension(path, ".ply .pcd .xyz .txt .pts .csv");
}

}  // namespace texgrid::formats
