#pragma once
// `scans.yaml`: a set of colored scans with their scanner -> world poses (design.md).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "formats/pose.hpp"
#include "formats/status.hpp"

namespace texgrid::formats {

struct ScanEntry {
  std::string id;
  std::filesystem::path file;        ///< as written in the YAML (relative to the YAML's folder)
  Pose3 T_world_scanner = Pose3::Identity();
};

/// Per-scan and per-pair figures of a registration run (the `registration:` block).
struct ScanRegistration {
  std::string id;
  double fitness = 0.0;      ///< fraction of points with a correspondence within the inlier distance
  double rmse_m = 0.0;       ///< inlier RMSE [m]
  int iterations = 0;
  bool converged = false;
};
struct PairRegistration {
  std::string source, target;
  double fitness = 0.0;
  double rmse_m = 0.0;
  double overlap = 0.0;      ///< fraction of the source overlapping the target
  int iterations = 0;
  bool converged = false;
};
struct RegistrationBlock {
  std::string method;        ///< gicp | ndt | icp | targets
  std::vector<ScanRegistration> scans;
  std::vector<PairRegistration> pairs;
};

struct ScanSet {
  std::string frame = "world";
  std::vector<ScanEntry> scans;
  std::optional<RegistrationBlock> registration;
  std::filesystem::path base_dir;    ///< folder of the YAML; scan files resolve against it

  std::filesystem::path resolve(const ScanEntry& scan) const {
    return scan.file.is_absolute() ? scan.file : base_dir / scan.file;
  }
};

/// Validates: every scan file exists, quaternions have unit norm (within 1e-3), ids are unique.
Result<ScanSet> read_scan_set(const std::filesystem::path& path);
/// Writes atomically; scan paths are written as stored (keep them relative to `path`'s folder).
Status write_scan_set(const std::filesystem::path& path, const ScanSet& scans);

}  // namespace texgrid::formats
