#pragma once
// What the three laser models share: their configuration, the subsampled beams of a scan in the
// robot frame (the laser is mounted with an offset: laser_pose vs robot_pose in the log), and the
// distance field of the map's occupied cells.
#include <cstddef>
#include <vector>

#include "formats/grid2d.hpp"
#include "formats/robot_log.hpp"

namespace texgrid::localize {

struct LaserModelConfig {
  std::size_t beams = 60;        ///< beams used per scan, evenly spread over the scan
  double max_range = 0.0;        ///< [m] readings at or beyond are "no return"; 0: the scan's
  double sigma_hit = 0.2;        ///< [m] std of a hit around the expected range / nearest wall
  double z_hit = 0.85;           ///< mixture weight of the Gaussian hit
  double z_short = 0.05;         ///< beam model: weight of unexpected obstacles (exponential)
  double lambda_short = 0.1;     ///< [1/m] beam model: rate of the short-reading exponential
  double z_max = 0.05;           ///< weight of the max-range (no return) reading
  double z_rand = 0.05;          ///< weight of the uniform random reading over [0, max_range]
  double max_distance = 2.0;     ///< [m] likelihood field: distances are clamped here
  double likelihood_scale = 0.5; ///< multiplies the summed log-likelihood: beams are not independent
  // Propagation model: stopping probability of a full cell, from occupancy when the map has none.
  double p_stop_occupied = 0.9;
  double p_stop_free = 0.01;
  double p_stop_unknown = 0.3;
};

/// The beams of one scan, subsampled, in the robot frame.
struct BeamSet {
  double origin_x = 0.0, origin_y = 0.0;  ///< laser position in the robot frame [m]
  std::vector<double> range;              ///< [m]
  std::vector<double> cos_b, sin_b;       ///< beam direction in the robot frame
  std::vector<bool> no_return;            ///< reading >= max range, or invalid
  std::vector<double> end_x, end_y;       ///< end points of the returning beams, robot frame [m]
  std::vector<float> end_x_f, end_y_f;    ///< the same in float (the likelihood field's hot loop)
  double max_range = 0.0;                 ///< [m] in effect
  std::size_t size() const { return range.size(); }
};

BeamSet select_beams(const formats::LaserScan& scan, const LaserModelConfig& config);

/// The laser model of calibrate-motion's EM (motion_em.hpp): the E-step needs the path posterior,
/// so the scan's likelihood rather than a tracker's robust, flattened one: 180 beams, sigma_hit
/// one map cell but at least 5 cm, no tempering (likelihood_scale 1). With the tracking defaults
/// (60 beams, 0.2 m, 0.5) the laser pins a 0.5 m increment no better than the odometry does, and
/// EM fits the paths' own error (docs/experiments.md). Other fields as `base`.
LaserModelConfig em_laser_config(LaserModelConfig base, double map_resolution);

/// Euclidean distance [m] from each cell centre to the nearest occupied cell centre (exact,
/// OpenCV's Felzenszwalb transform); max_distance where there is none.
std::vector<float> distance_to_occupied(const formats::Grid2D& grid, double max_distance);

/// log N(d; 0, sigma) density.
double log_gaussian(double d, double sigma);

}  // namespace texgrid::localize
