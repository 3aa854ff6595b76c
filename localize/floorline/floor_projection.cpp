#include "localize/floorline/floor_projection.hpp"

#include <cmath>

namespace texgrid::localize {

std::optional<FloorPoint> back_project(double u, double v, const formats::CameraConfig& camera) {
  const double a = (u - camera.cx()) / camera.fx();  // normalized image x (right)
  const double b = (v - camera.cy()) / camera.fy();  // normalized image y (down)
  const double pitch = camera.pitch_deg * M_PI / 180.0;
  const double c = std::cos(pitch), s = std::sin(pitch);
  // Viewing ray in the robot frame: R_y(pitch) * (1, -a, -b) = (c - s*b, -a, -(s + c*b)).
  const double down = s + c * b;  // how fast the ray descends per unit length along it
  if (down <= 1e-9) return std::nullopt;
  const double h = camera.height_m;
  const double forward = h * (c - s * b) / down;  // eq. (3) for pitch 0: H*f/r
  const double left = -h * a / down;              // eq. (4) for pitch 0: -c*H/r
  if (forward <= 0.0) return std::nullopt;

  FloorPoint p;
  p.xy = Eigen::Vector2d(camera.x_m + forward, camera.y_m + left);  // eqs. (3)-(4): + offsets a, b
  p.range_m = p.xy.norm();
  if (p.range_m < 1e-9) return std::nullopt;  // the point under the robot base has no bearing
  p.bearing_rad = std::atan2(p.xy.y(), p.xy.x());
  // d(x, y)/d(u, v), differentiated by hand from the two lines above.
  Eigen::Matrix2d J_xy_uv;
  J_xy_uv << 0.0, -h / (camera.fy() * down * down),                     // dx/du, dx/dv
      -h / (camera.fx() * down), h * a * c / (camera.fy() * down * down);  // dy/du, dy/dv
  // d(range, bearing)/d(x, y), eq. (6).
  const double r = p.range_m;
  Eigen::Matrix2d J_rb_xy;
  J_rb_xy << p.xy.x() / r, p.xy.y() / r, -p.xy.y() / (r * r), p.xy.x() / (r * r);
  p.jacobian = J_rb_xy * J_xy_uv;
  return p;
}

Eigen::Matrix2d range_bearing_covariance(const FloorPoint& point, double sigma_col_px, double sigma_row_px) {
  const Eigen::Matrix2d pixel_cov =
      Eigen::Vector2d(sigma_col_px * sigma_col_px, sigma_row_px * sigma_row_px).asDiagonal();
  return point.jacobian * pixel_cov * point.jacobian.transpose();
}

}  // namespace texgrid::localize
