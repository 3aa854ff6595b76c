#pragma once
// Odometry degradation whose error structure neither of texgrid's motion models has (both scale
// their noise with the step's distance and turn): a constant heading bias and a heading noise per
// step, whatever its length, and wheel-slip bursts (stretches where the wheels spin, so the
// odometry over-counts the distance and turns towards the slipping side). For the corrected
// CARMEN logs, whose odometry is the corrected pose, at three named levels.
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "formats/pose.hpp"
#include "formats/robot_log.hpp"

namespace texgrid::localize {

struct OdometryDegradationConfig {
  double translation_sigma = 0.05;        ///< [m/m] random error of each step's distance
  double rotation_sigma = 2.0 * M_PI / 180;  ///< [rad] random heading error per moving step
  double heading_bias = 0.5 * M_PI / 180;    ///< [rad] systematic heading error per moving step
  double slip_rate = 0.02;                ///< [1/m] bursts start at this rate per metre travelled
  double slip_length = 1.0;               ///< [m] a burst lasts this far
  double slip_excess = 0.3;               ///< [m/m] distance over-counted during a burst
  double slip_turn = 2.0 * M_PI / 180;    ///< [rad/m] heading error during a burst (random side)
  double min_step = 1e-3;                 ///< [m, rad] steps below this in both are standing still
};

/// "mild" (2%, 0.5 deg/step noise, 0.2 deg/step bias, rare 20% slips), "realistic" (5%, 2 deg,
/// 0.5 deg, 30% slips every 50 m: the 5% / 1-3 deg of a typical indoor base), "bad" (10%, 3 deg,
/// 1 deg, 50% slips every 20 m); nullopt for another name.
std::optional<OdometryDegradationConfig> odometry_degradation_level(std::string_view name);
/// The level names, mildest first.
const std::vector<std::string_view>& odometry_degradation_levels();

/// The path integrated from the first pose with degraded increments (seeded).
std::vector<formats::Pose2> degrade_odometry(const std::vector<formats::Pose2>& poses,
                                             const OdometryDegradationConfig& config, std::uint64_t seed);

/// Replaces each scan's robot_pose (and laser_pose, keeping the mounting offset) by degraded odometry.
void degrade_scan_odometry(formats::RobotLog& log, const OdometryDegradationConfig& config, std::uint64_t seed);

/// Keeps the first scan and each one that moved min_translation or turned min_rotation since the
/// last kept (logs recorded at very different scan rates then have comparable steps).
void thin_scans(formats::RobotLog& log, double min_translation, double min_rotation);

}  // namespace texgrid::localize
