#pragma once
// texgrid's robot runs and localization estimates written as rosbag2 folders, so ROS tools can
// replay them: scans, odometry, the laser mount and reference poses; estimates and particle clouds.
#include <filesystem>
#include <string>
#include <vector>

#include "formats/robot_log.hpp"
#include "formats/status.hpp"
#include "formats/trajectory.hpp"

namespace texgrid::formats::rosbag {

struct RunBagFrames {
  std::string odom = "odom", base = "base_link", laser = "laser", map = "map";
};

/// /scan (LaserScan), /odom (Odometry; a log without odometry readings gets each scan's robot_pose),
/// /tf (odom -> base), /tf_static (base -> laser, from the first
/// scan's laser_pose vs robot_pose), /ground_truth (PoseStamped in the map frame) when the log has one.
/// Times are the log's seconds as nanoseconds.
Status write_robot_log_bag(const std::filesystem::path& dir, const RobotLog& log, const RunBagFrames& frames = {});

/// One estimate: the pose, its 3 x 3 (x, y, yaw) covariance row-major, and optionally the particles.
struct EstimateStep {
  double t = 0.0;
  Pose2 pose;
  double covariance[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  std::vector<Pose2> particles;  ///< empty: no /particlecloud message at this step
};

/// /amcl_pose (PoseWithCovarianceStamped) per step and /particlecloud (PoseArray) where a step has
/// particles, in the map frame, as ROS amcl publishes them.
Status write_estimate_bag(const std::filesystem::path& dir, const std::vector<EstimateStep>& steps,
                          const RunBagFrames& frames = {});

}  // namespace texgrid::formats::rosbag
