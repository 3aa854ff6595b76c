#pragma once
// In-memory fixtures for the localization tests: an asymmetric synthetic floor map, a tiny laser
// simulator (its own ray marcher, independent of the library's), and a robot run with noisy odometry.
#include <cmath>
#include <random>
#include <vector>

#include "formats/grid2d.hpp"
#include "formats/robot_log.hpp"
#include "localize/core/odometry_noise.hpp"

namespace texgrid::localize::fixtures {

inline void fill_box(formats::Grid2D& g, double x0, double y0, double x1, double y1, formats::Cell c) {
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const auto p = g.cell_center(x, y);
      if (p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1) g.at(x, y) = c;
    }
  }
}

/// 12 m x 8 m: outer walls, a partition with a door, and a few boxes (no symmetry).
inline formats::Grid2D make_world() {
  formats::Grid2D g;
  g.resolution = 0.05, g.width = 240, g.height = 160, g.origin = {0.0, 0.0};
  g.cells.assign(std::size_t(g.width) * g.height, formats::Cell::kFree);
  using formats::Cell;
  fill_box(g, 0.0, 0.0, 12.0, 0.2, Cell::kOccupied);
  fill_box(g, 0.0, 7.8, 12.0, 8.0, Cell::kOccupied);
  fill_box(g, 0.0, 0.0, 0.2, 8.0, Cell::kOccupied);
  fill_box(g, 11.8, 0.0, 12.0, 8.0, Cell::kOccupied);
  fill_box(g, 7.0, 0.0, 7.2, 3.0, Cell::kOccupied);   // partition with a door at y 3..4.5
  fill_box(g, 7.0, 4.5, 7.2, 8.0, Cell::kOccupied);
  fill_box(g, 2.0, 5.0, 3.0, 6.5, Cell::kOccupied);   // boxes
  fill_box(g, 4.5, 1.0, 5.0, 2.2, Cell::kOccupied);
  fill_box(g, 9.0, 6.0, 10.5, 6.4, Cell::kOccupied);
  fill_box(g, 9.5, 1.2, 9.9, 1.6, Cell::kOccupied);
  return g;
}

/// Range along a ray by marching in 1 cm steps until an occupied cell (or max_range).
inline double march(const formats::Grid2D& g, double x, double y, double a, double max_range) {
  for (double t = 0.0; t < max_range; t += 0.01) {
    const auto c = g.world_to_cell({x + t * std::cos(a), y + t * std::sin(a)});
    if (!g.in_bounds(c.x(), c.y())) return max_range;
    if (g.at(c.x(), c.y()) == formats::Cell::kOccupied) return t;
  }
  return max_range;
}

/// 181 beams over 180 degrees, laser 0.1 m ahead of the base, Gaussian range noise.
inline formats::LaserScan simulate_scan(const formats::Grid2D& g, const formats::Pose2& robot, double t,
                                        std::mt19937_64& rng, double noise = 0.02, double max_range = 8.0) {
  formats::LaserScan s;
  s.t = t, s.start_angle = -M_PI / 2, s.angular_resolution = M_PI / 180.0, s.max_range = max_range;
  s.robot_pose = robot;
  s.laser_pose = formats::compose(robot, {0.1, 0.0, 0.0});
  std::normal_distribution<double> n(0.0, noise);
  for (int i = 0; i < 181; ++i) {
    const double r = march(g, s.laser_pose.x, s.laser_pose.y, s.laser_pose.yaw + s.bearing(i), max_range);
    s.ranges.push_back(float(r >= max_range ? max_range : std::max(0.0, r + n(rng))));
  }
  return s;
}

/// A path through both rooms: (length [m], turn [rad]) legs, one scan every 0.1 m / 0.1 rad.
inline std::vector<formats::Pose2> make_path() {
  std::vector<formats::Pose2> path{{1.0, 1.0, 0.0}};
  const std::vector<std::pair<double, double>> legs = {
      {2.5, M_PI / 2}, {1.8, -M_PI / 2}, {5.5, -M_PI / 2}, {2.2, M_PI}, {3.0, 0.0}};
  for (const auto& [length, turn] : legs) {
    for (double d = 0.1; d <= length + 1e-9; d += 0.1) path.push_back(formats::compose(path.back(), {0.1, 0, 0}));
    const int steps = int(std::ceil(std::abs(turn) / 0.1));
    for (int k = 0; k < steps; ++k) path.push_back(formats::compose(path.back(), {0.0, 0.0, turn / steps}));
  }
  return path;
}

/// The run: ground truth, and scans whose odometry is the truth degraded (seeded).
inline formats::RobotLog make_run(const formats::Grid2D& g, std::uint64_t seed) {
  const auto truth = make_path();
  OdometryNoiseConfig noise;
  const auto odom = degrade_odometry(truth, noise, seed);
  std::mt19937_64 rng(seed + 1);
  formats::RobotLog log;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double t = 0.1 * double(i);
    auto scan = simulate_scan(g, truth[i], t, rng);
    // The odometry frame starts elsewhere: only increments may matter to the filter.
    const formats::Pose2 odom_frame{-3.0, 5.0, 0.7};
    scan.robot_pose = formats::compose(odom_frame, odom[i]);
    scan.laser_pose = formats::compose(scan.robot_pose, {0.1, 0.0, 0.0});
    log.scans.push_back(std::move(scan));
    log.groundtruth.push_back({t, formats::to_pose3(truth[i])});
  }
  return log;
}

}  // namespace texgrid::localize::fixtures
