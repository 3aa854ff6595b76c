#pragma once
// `targets.yaml`: surveyed target centres per scan, in scanner coordinates, for `texgrid register
// --targets`. Layout:
//   scans:
//     scan_00: {T1: [x, y, z], T2: [x, y, z], T3: [x, y, z]}
//     scan_01: {T1: [x, y, z], ...}
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>

#include "formats/status.hpp"

namespace texgrid::formats {

struct TargetSet {
  /// scan id -> target name -> centre [m] in that scan's scanner frame
  std::map<std::string, std::map<std::string, Eigen::Vector3d>> scans;
};

/// Errors (kBadInput) name the file, the line, the scan and the target.
Result<TargetSet> read_targets(const std::filesystem::path& path);

}  // namespace texgrid::formats
