#pragma once
// A sensor_msgs/LaserScan as texgrid's planar scan: bearings increasing counter-clockwise in the
// laser's floor-projected frame (negative angle_increment and upside-down mounts reversed), every
// reading that is no return (inf, NaN, 0, below range_min, above range_max) set to max_range.
#include "formats/pose.hpp"
#include "formats/robot_log.hpp"
#include "formats/rosbag/messages.hpp"

namespace texgrid::formats::rosbag {

struct ScanConversionStats {
  std::size_t beams = 0, no_return = 0;
};

/// `T_base_laser`: the laser in the robot base frame (from the transform tree); its floor projection
/// becomes the mount. `robot_pose` is the base in the odometry frame at the scan's time `t`.
LaserScan convert_scan(const LaserScanMsg& msg, const Pose3& T_base_laser, const Pose2& robot_pose, double t,
                       ScanConversionStats* stats = nullptr);

/// Whether the laser's z axis points down in the base frame (mirrored bearings on the floor plane).
bool is_upside_down(const Pose3& T_base_laser);

}  // namespace texgrid::formats::rosbag
