#pragma once
// A level map frame: handheld and robot RGB-D poses are not gravity-aligned, so a floor map of
// their world is a side view. The floor is found as the lowest large plane below the sensors
// whose normal lies near the sensors' mean up-vector; the map is rotated so that it becomes z = 0
// (or, when no floor is seen, so that the mean up-vector becomes +z).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"

namespace texgrid::pipeline {

struct LevelConfig {
  double voxel_m = 0.05;               ///< [m] the map is thinned to this before the plane search
  double plane_distance_m = 0.03;      ///< [m] RANSAC inlier distance
  double min_plane_fraction = 0.02;    ///< a floor candidate holds at least this fraction of the thinned map
  double max_tilt_rad = 0.8;           ///< [rad] a floor's normal lies within this of the sensors' up-vector
  double min_below_sensors_m = 0.3;    ///< [m] a floor lies at least this far below every sensor
  int max_planes = 10;                 ///< the largest planes examined
  int ransac_iterations = 1500;
  std::uint64_t seed = 1;
};

struct LevelFrame {
  formats::Pose3 T_levelled_world = formats::Pose3::Identity();  ///< rotation (and floor height) applied to the map
  std::string source;                ///< "floor plane" | "camera up-vector" | "none" (nothing to level on)
  Eigen::Vector3d up_world = Eigen::Vector3d::UnitZ();  ///< the up direction found, in the frame before levelling
  double tilt_rad = 0.0;             ///< angle between that frame's z and up
  std::size_t floor_points = 0;      ///< inliers of the floor plane (thinned map)
};

/// The sensors' consistent up axis: of each pose's x, y and z axes, the one whose mean over the
/// poses is longest: z is a scanner's up, y a camera's down (optical frame), x is signed so that
/// most of `map` lies below the sensors. Unit; `consistency` gets the mean's length (1: all agree).
Eigen::Vector3d sensor_up_hint(const std::vector<formats::Pose3>& T_world_sensor, const formats::ColorCloud& map,
                               double& consistency);

/// The levelling of `map` (world frame, any density) seen from sensors at T_world_sensor.
LevelFrame find_level_frame(const formats::ColorCloud& map, const std::vector<formats::Pose3>& T_world_sensor,
                            const LevelConfig& config = {});

/// Unit normal (least squares) of the points of `cloud` within distance_m of the plane through
/// `point` with normal `normal`, oriented like `normal`; `normal` itself when fewer than 3.
Eigen::Vector3d refit_plane_normal(const formats::ColorCloud& cloud, const Eigen::Vector3d& point,
                                   const Eigen::Vector3d& normal, double distance_m, std::size_t* inliers = nullptr);

}  // namespace texgrid::pipeline
