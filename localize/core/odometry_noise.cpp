#include "localize/core/odometry_noise.hpp"

#include <cmath>
#include <random>

namespace texgrid::localize {

std::vector<formats::Pose2> degrade_odometry(const std::vector<formats::Pose2>& poses,
                                             const OdometryNoiseConfig& c, std::uint64_t seed) {
  std::vector<formats::Pose2> out;
  if (poses.empty()) return out;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  out.push_back(poses.front());
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const auto delta = formats::between(poses[i], poses[i - 1]);
    const double d = std::hypot(delta.x, delta.y);
    const double scale = 1.0 + c.translation_bias + c.translation_sigma * g(rng);
    const double turn_error = c.drift_bias * d + c.drift_sigma * d * g(rng) + c.rotation_sigma * delta.yaw * g(rng);
    const formats::Pose2 noisy{delta.x * scale, delta.y * scale, delta.yaw + turn_error};
    out.push_back(formats::compose(out.back(), noisy));
  }
  return out;
}

void degrade_scan_odometry(formats::RobotLog& log, const OdometryNoiseConfig& config, std::uint64_t seed) {
  set_scan_odometry(log, degrade_odometry(scan_odometry(log), config, seed));
}

std::vector<formats::Pose2> scan_odometry(const formats::RobotLog& log) {
  std::vector<formats::Pose2> poses;
  for (const auto& s : log.scans) poses.push_back(s.robot_pose);
  return poses;
}

void set_scan_odometry(formats::RobotLog& log, const std::vector<formats::Pose2>& poses) {
  for (std::size_t i = 0; i < log.scans.size(); ++i) {
    auto& s = log.scans[i];
    const auto laser_in_robot = formats::between(s.laser_pose, s.robot_pose);
    s.robot_pose = poses[i];
    s.laser_pose = formats::compose(poses[i], laser_in_robot);
  }
}

}  // namespace texgrid::localize
