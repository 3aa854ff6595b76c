#pragma once
// A robot run like the paper's: an iRobot Create driven along the world's waypoint loop, taking
// one camera image and one 2D laser scan every 0.5 m of travel or 25 deg of turning, with odometry
// corrupted by motion noise (motion_noise.hpp).
#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <vector>

#include "formats/camera_config.hpp"
#include "formats/robot_log.hpp"
#include "render/shading.hpp"
#include "render/triangle_scene.hpp"
#include "sim/motion_noise.hpp"

namespace texgrid::sim {

/// A Hokuyo URG-04LX: 240 deg, 682 beams, 4 m.
struct LaserConfig {
  double fov_deg = 240.0;
  int beams = 682;
  double max_range_m = 4.0;
  double sigma_m = 0.01;        ///< range noise below 1 m [m]
  double sigma_fraction = 0.01; ///< range noise beyond 1 m, as a fraction of the range
  double x_m = 0.1;             ///< mounted forward of the base [m]
  double height_m = 0.15;       ///< above the floor [m]
};

struct RobotConfig {
  double radius_m = 0.17;          ///< iRobot Create, 0.34 m across
  double speed_mps = 0.3;
  double turn_rate_rps = 0.6;
  double frame_distance_m = 0.5;   ///< a camera image + laser scan every this much travel ...
  double frame_turn_deg = 25.0;    ///< ... or this much turning
  double step_m = 0.05;            ///< odometry integration step [m]
  double step_deg = 5.0;           ///< odometry integration step when turning in place [deg]
  MotionNoise motion;
  LaserConfig laser;
  formats::CameraConfig camera;    ///< 48 deg HFOV at 0.19 m, 320 x 240
  double image_noise_sigma = 3.0;  ///< Gaussian pixel noise [8-bit levels]
  int max_frames = 0;              ///< stop after this many frames (0 = the whole loop)
};

struct RobotRun {
  formats::RobotLog log;               ///< odometry, scans, image entries, camera, ground truth
  std::vector<cv::Mat> images;         ///< one BGR image per log.images entry
  std::vector<formats::Pose2> path;    ///< the true poses of every integration step
};

/// The true path: from waypoint 0 facing waypoint 1, turn in place towards each next waypoint and
/// drive straight to it, closing the loop at waypoint 0. Steps of at most step_m / step_deg.
std::vector<formats::Pose2> waypoint_path(const std::vector<Eigen::Vector2d>& waypoints, const RobotConfig& config);

/// Laser ranges from a true pose on the floor at world z `floor_z_m` (glass passed through,
/// no_return surfaces read max range).
std::vector<float> simulate_laser(const render::TriangleScene& scene, const formats::Pose2& T_world_base,
                                  const LaserConfig& laser, std::uint64_t seed, std::uint64_t stream,
                                  double floor_z_m = 0.0);

/// The whole run on the floor at world z `floor_z_m` (a building's storey; the ground truth poses
/// carry it as their z). Deterministic in `seed`. `progress` gets the fraction of frames done.
RobotRun simulate_robot(const render::TriangleScene& scene, const render::Lighting& lighting,
                        const std::vector<Eigen::Vector2d>& waypoints, const RobotConfig& config, std::uint64_t seed,
                        const std::function<void(double)>& progress = {}, double floor_z_m = 0.0);

}  // namespace texgrid::sim
