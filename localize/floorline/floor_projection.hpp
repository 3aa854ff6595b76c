#pragma once
// Flat-floor back-projection of an image pixel into the robot frame (the paper's eqs. 1-5) and the
// range-bearing covariance of a pixel uncertainty pushed through its Jacobian (eq. 7).
//
// Pixel convention: (col, row) integer indices; the pinhole model sees the pixel's centre at
// u = col + 0.5, v = row + 0.5, so that cx = width / 2 is the middle of the image (CameraConfig).
// Robot frame: base on the floor, x forward, y left, z up; bearing counter-clockwise from +x.
#include <Eigen/Core>
#include <optional>

#include "formats/camera_config.hpp"

namespace texgrid::localize {

/// A floor point seen at one pixel, in the robot frame.
struct FloorPoint {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  ///< [m] robot frame
  double range_m = 0.0;                          ///< sqrt(x^2 + y^2), eq. (6)
  double bearing_rad = 0.0;                      ///< atan2(y, x), eq. (6)
  /// d(range, bearing) / d(u, v): rows range and bearing, columns image column u and row v.
  Eigen::Matrix2d jacobian = Eigen::Matrix2d::Zero();
};

/// Intersects the viewing ray through image point (u, v) [px, continuous] with the floor z = 0.
/// Generalizes the paper's horizontal camera (eqs. 3-4) to a pitched one: with pitch 0 this is
/// x = x_m + H*f/(v - cy) and y = y_m - (u - cx)*H/(v - cy). Returns nothing for a ray at or above
/// the horizon (it never meets the floor in front of the camera).
std::optional<FloorPoint> back_project(double u, double v, const formats::CameraConfig& camera);

/// Eq. (7): Lambda_{R,theta} = J Lambda_{r,c} J^T with Lambda_{r,c} = diag(sigma_col^2, sigma_row^2).
Eigen::Matrix2d range_bearing_covariance(const FloorPoint& point, double sigma_col_px, double sigma_row_px);

}  // namespace texgrid::localize
