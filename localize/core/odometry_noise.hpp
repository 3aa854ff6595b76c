#pragma once
// Degraded odometry for logs whose odometry is already the corrected pose (the CARMEN
// "corrected" logs): re-integrates each increment with a systematic error (scale, drift) and
// random noise, so that localization has something to correct.
#include <cstdint>
#include <vector>

#include "formats/pose.hpp"
#include "formats/robot_log.hpp"

namespace texgrid::localize {

struct OdometryNoiseConfig {
  double translation_sigma = 0.05;   ///< [m/m] random error of each travelled distance
  double rotation_sigma = 0.05;      ///< [rad/rad] random error of each turn
  double drift_sigma = 0.02;         ///< [rad/m] random heading error per metre travelled
  double translation_bias = 0.03;    ///< [m/m] systematic scale error (wheel radius)
  double drift_bias = 0.02;          ///< [rad/m] systematic heading drift (wheel base)
  bool enabled() const {
    return translation_sigma > 0 || rotation_sigma > 0 || drift_sigma > 0 || translation_bias != 0 || drift_bias != 0;
  }
};

/// The same path integrated from the first pose with noisy increments.
std::vector<formats::Pose2> degrade_odometry(const std::vector<formats::Pose2>& poses,
                                             const OdometryNoiseConfig& config, std::uint64_t seed);

/// Replaces each scan's robot_pose (and laser_pose, keeping the mounting offset) by degraded
/// odometry; the log's odometry readings are left as they are.
void degrade_scan_odometry(formats::RobotLog& log, const OdometryNoiseConfig& config, std::uint64_t seed);

/// The scans' robot poses, in log order.
std::vector<formats::Pose2> scan_odometry(const formats::RobotLog& log);
/// Sets scan i's robot pose to poses[i] and moves its laser pose with it (the mount stays).
void set_scan_odometry(formats::RobotLog& log, const std::vector<formats::Pose2>& poses);

}  // namespace texgrid::localize
