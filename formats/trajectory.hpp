#pragma once
// Trajectories: TUM (`t tx ty tz qx qy qz qw`) and KITTI (3x4 row-major, one pose per line).
#include <filesystem>
#include <istream>
#include <ostream>
#include <vector>

#include "formats/pose.hpp"
#include "formats/status.hpp"

namespace texgrid::formats {

struct StampedPose {
  double t = 0.0;  ///< [s]
  Pose3 pose = Pose3::Identity();
};
using Trajectory = std::vector<StampedPose>;

/// `source` names the input in errors ("file.tum: line 3: ...").
Result<Trajectory> read_tum(std::istream& in, const std::string& source);
Result<Trajectory> read_tum(const std::filesystem::path& path);
void write_tum(std::ostream& out, const Trajectory& trajectory);
Status write_tum(const std::filesystem::path& path, const Trajectory& trajectory);

/// KITTI has no timestamps: read poses get t = line index.
Result<Trajectory> read_kitti(std::istream& in, const std::string& source);
Result<Trajectory> read_kitti(const std::filesystem::path& path);
void write_kitti(std::ostream& out, const Trajectory& trajectory);
Status write_kitti(const std::filesystem::path& path, const Trajectory& trajectory);

}  // namespace texgrid::formats
