#pragma once
// Inspecting a floorline scan: the rays drawn on the image plane, the scan drawn top-down in the
// robot frame beside a true laser scan (the paper's Figs. 6-8), and the agreement with that laser.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "formats/robot_log.hpp"
#include "localize/floorline/floorline.hpp"

namespace texgrid::localize {

/// The dilated boundary image in gray with every ray: green up to its hit (red dot), blue when
/// it left the image without one. BGR, image size.
cv::Mat draw_rays(const FloorlineResult& result);

struct TopDownStyle {
  double extent_m = 4.0;  ///< metres shown ahead of the robot (and to either side)
  int size_px = 600;      ///< output width and height [px]
};

/// Top-down plot, robot at the bottom middle looking up (+x up, +y left), 1 m grid: floorline
/// readings as blue crosses with their 1-sigma range bar, laser points as black dots. BGR.
cv::Mat draw_scan_top_down(const std::vector<FloorlineReading>& scan, const std::vector<Eigen::Vector2d>& laser_xy,
                           const TopDownStyle& style = {});

/// The returns (range < max_range) of a laser scan as points in the robot base frame.
std::vector<Eigen::Vector2d> laser_points_in_robot_frame(const formats::LaserScan& scan);

struct LaserAgreement {
  int compared = 0;                     ///< readings with a laser return at the same bearing
  double median_abs_error_m = 0.0;
  double median_abs_relative_error = 0.0;  ///< |r_floorline - r_laser| / r_laser
  std::vector<double> relative_errors;     ///< every pair's |r_floorline - r_laser| / r_laser
};

/// Pairs each floorline reading within `max_range_m` with the laser point nearest in bearing (seen
/// from the robot base, within `max_bearing_gap_rad`) and summarizes the range differences.
LaserAgreement compare_with_laser(const std::vector<FloorlineReading>& scan,
                                  const std::vector<Eigen::Vector2d>& laser_xy, double max_range_m = 3.0,
                                  double max_bearing_gap_rad = 0.02);

}  // namespace texgrid::localize
