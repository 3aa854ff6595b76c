#pragma once
// `scans.yaml`: a set of colored scans with their scanner -> world poses (design.md).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "formats/cloud_io.hpp"
#include "formats/pose.hpp"
#include "formats/status.hpp"

namespace texgrid::formats {

struct ScanEntry {
  std::string id;
  std::filesystem::path file;        ///< as written in the YAML (relative to the YAML's folder)
  Pose3 T_world_scanner = Pose3::Identity();  ///< maps the file's coordinates (the scan's, with `scan`) to the world
  /// false: the entry has no `pose` (e.g. `ingest scans` of plain point-cloud files); T_world_scanner is
  /// identity then and means nothing until `register` finds the pose.
  bool pose_known = true;
  std::optional<std::size_t> scan = std::nullopt;  ///< one scan of a multi-scan .e57 file (its /data3D index, from 0)
  /// The stated uncertainty of the pose (`sigma_m`, `sigma_deg`): how far registration may move it
  /// without overwhelming evidence. Absent: registration's default for the pose's source.
  std::optional<double> sigma_m = std::nullopt;
  std::optional<double> sigma_deg = std::nullopt;
};

/// Per-scan and per-pair figures of a registration run (the `registration:` block).
struct ScanRegistration {
  std::string id;
  double fitness = 0.0;      ///< fraction of points with a correspondence within the inlier distance
  double rmse_m = 0.0;       ///< inlier RMSE [m]
  int iterations = 0;
  bool converged = false;
  /// The figures that catch a slide (registration.hpp's ScanOutcome): the move from the initial
  /// pose against its uncertainty, the weakest direction of the alignment, and the verdict.
  double moved_m = 0.0;
  double moved_deg = 0.0;
  double move_sigmas = 0.0;
  int degenerate_directions = 0;
  std::string degenerate = {};      ///< which directions, e.g. "translation along (0.98, 0.10, 0.00)"
  double smallest_eigenvalue = 0.0;
  double eigenvalue_ratio = 0.0;
  bool suspect = false;
  std::string suspect_reason = {};  ///< empty unless suspect
};
struct PairRegistration {
  std::string source, target;
  double fitness = 0.0;
  double rmse_m = 0.0;
  double overlap = 0.0;      ///< fraction of the source overlapping the target
  int iterations = 0;
  bool converged = false;
  double disagreement_m = 0.0;  ///< the pair's own alignment against the final poses (pose graph residual)
  double weight = 1.0;          ///< the pose graph's robust weight of this pair (below 0.5: down-weighted)
  int degenerate_directions = 0;
  double eigenvalue_ratio = 0.0;
};
/// The rotation `register --level` applied to the whole map (floor at z = 0).
struct LevelRecord {
  Pose3 T_levelled_original = Pose3::Identity();  ///< maps the frame before levelling into the levelled one
  std::string source;        ///< "floor plane" | "camera up-vector"
  double tilt_deg = 0.0;     ///< how far the old z axis was from up
};
/// A pair tried by registration without initial poses (`candidate_pairs:`).
struct CandidatePairRegistration {
  std::string source, target;
  std::size_t matches = 0;   ///< mutual feature matches
  std::size_t inliers = 0;   ///< of those, consistent with the robust estimate
  double fitness = 0.0;      ///< of the fine alignment from that estimate
  double overlap = 0.0;
  bool kept = false;         ///< used to place the scans
  std::string why;           ///< why not kept
};
struct RegistrationBlock {
  std::string method;        ///< gicp | ndt | icp | targets
  std::vector<ScanRegistration> scans;
  std::vector<PairRegistration> pairs;
  std::vector<CandidatePairRegistration> candidate_pairs;  ///< registration without poses only
  std::vector<std::string> left_out;  ///< scans not registered, "id: why"
};

struct ScanSet {
  std::string frame = "world";
  /// Where the world frame's origin lies in the source files' frame (`origin: [x, y, z]`, written
  /// by `ingest` of georeferenced E57/PTX files, whose poses it is subtracted from); zero when absent.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::vector<ScanEntry> scans;
  std::optional<RegistrationBlock> registration;
  std::optional<LevelRecord> level;  ///< written by `register --level`
  std::filesystem::path base_dir;    ///< folder of the YAML; scan files resolve against it

  std::filesystem::path resolve(const ScanEntry& scan) const {
    return scan.file.is_absolute() ? scan.file : base_dir / scan.file;
  }
};

/// Validates: every scan file exists, quaternions have unit norm (within 1e-3), ids are unique,
/// `scan: N` names an existing scan of an .e57 file (whose E57 pose, less `origin`, is the default
/// `pose` then), a scan entry has no fields but id, file, scan and pose. An entry without `pose`
/// (and without `scan`) has an unknown pose (ScanEntry::pose_known).
Result<ScanSet> read_scan_set(const std::filesystem::path& path);
/// Writes atomically; scan paths are written as stored (keep them relative to `path`'s folder);
/// scans whose pose is not known are written without `pose`.
Status write_scan_set(const std::filesystem::path& path, const ScanSet& scans);

/// A scan's points ready for registration or mapping: the cloud (one E57 scan with `scan: N`,
/// the whole file otherwise) with its local origin folded into the pose, so that
/// T_world_cloud * point is the world position (T_world_cloud = T_world_scanner * origin).
struct ScanCloud {
  ColorCloud cloud;                  ///< origin zero
  CloudFileInfo info;
  Pose3 T_world_cloud = Pose3::Identity();
  Eigen::Vector3d folded_origin = Eigen::Vector3d::Zero();  ///< T_world_scanner = T_world_cloud * Translation(-folded_origin)
};
Result<ScanCloud> read_scan_cloud(const ScanSet& set, const ScanEntry& entry, const ProgressFn& progress = {});

}  // namespace texgrid::formats

namespace texgrid::formats {
/// kBadInput naming the first scan of `set` without a known pose (commands that need every pose:
/// build, mesh), or ok.
Status require_known_poses(const ScanSet& set, const std::filesystem::path& path);
}  // namespace texgrid::formats
