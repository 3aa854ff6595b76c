#include "localize/core/odometry_degradation.hpp"
#include "localize/core/odometry_noise.hpp"

#include <cmath>
#include <random>

namespace texgrid::localize {

const std::vector<std::string_view>& odometry_degradation_levels() {
  static const std::vector<std::string_view> names = {"mild", "realistic", "bad"};
  return names;
}

std::optional<OdometryDegradationConfig> odometry_degradation_level(std::string_view name) {
  constexpr double deg = M_PI / 180.0;
  OdometryDegradationConfig c;  // realistic
  if (name == "mild") {
    c.translation_sigma = 0.02, c.rotation_sigma = 0.5 * deg, c.heading_bias = 0.2 * deg;
    c.slip_rate = 0.01, c.slip_excess = 0.2, c.slip_turn = 1.0 * deg;
  } else if (name == "bad") {
    c.translation_sigma = 0.10, c.rotation_sigma = 3.0 * deg, c.heading_bias = 1.0 * deg;
    c.slip_rate = 0.05, c.slip_excess = 0.5, c.slip_turn = 5.0 * deg;
  } else if (name != "realistic") {
    return std::nullopt;
  }
  return c;
}

std::vector<formats::Pose2> degrade_odometry(const std::vector<formats::Pose2>& poses,
                                             const OdometryDegradationConfig& c, std::uint64_t seed) {
  std::vector<formats::Pose2> out;
  if (poses.empty()) return out;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double slip_left = 0.0, slip_side = 1.0;  // [m] of the current burst, its turn direction
  out.push_back(poses.front());
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const auto delta = formats::between(poses[i], poses[i - 1]);
    const double d = std::hypot(delta.x, delta.y);
    if (d < c.min_step && std::abs(delta.yaw) < c.min_step) {  // standing still: odometry does not drift
      out.push_back(formats::compose(out.back(), delta));
      continue;
    }
    if (slip_left <= 0.0 && u(rng) < 1.0 - std::exp(-c.slip_rate * d)) {
      slip_left = c.slip_length;
      slip_side = u(rng) < 0.5 ? -1.0 : 1.0;
    }
    const double slipping = std::min(slip_left, d);  // [m] of this step in the burst
    slip_left -= slipping;
    const double scale = 1.0 + c.translation_sigma * g(rng) + (d > 0.0 ? c.slip_excess * slipping / d : 0.0);
    const double turn_error = c.heading_bias + c.rotation_sigma * g(rng) + slip_side * c.slip_turn * slipping;
    out.push_back(formats::compose(out.back(), {delta.x * scale, delta.y * scale, delta.yaw + turn_error}));
  }
  return out;
}

void degrade_scan_odometry(formats::RobotLog& log, const OdometryDegradationConfig& config, std::uint64_t seed) {
  set_scan_odometry(log, degrade_odometry(scan_odometry(log), config, seed));
}

void thin_scans(formats::RobotLog& log, double min_translation, double min_rotation) {
  std::vector<formats::LaserScan> kept;
  for (auto& s : log.scans) {
    if (!kept.empty()) {
      const auto d = formats::between(s.robot_pose, kept.back().robot_pose);
      if (std::hypot(d.x, d.y) < min_translation && std::abs(d.yaw) < min_rotation) continue;
    }
    kept.push_back(std::move(s));
  }
  log.scans = std::move(kept);
}

}  // namespace texgrid::localize
