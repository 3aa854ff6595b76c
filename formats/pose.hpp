#pragma once
// Poses. 3D transforms are named by frames (T_world_sensor maps sensor coordinates to world);
// the robot's planar pose is (x, y, yaw) on the floor plane, z up (design.md conventions).
#include <Eigen/Geometry>
#include <cmath>

namespace texgrid::formats {

using Pose3 = Eigen::Isometry3d;

struct Pose2 {
  double x = 0.0;    ///< [m]
  double y = 0.0;    ///< [m]
  double yaw = 0.0;  ///< [rad], counter-clockwise from +x
};

/// Wraps an angle to (-pi, pi].
inline double wrap_angle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

/// a ⊕ b: b expressed in a's frame, composed onto a.
inline Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrap_angle(a.yaw + b.yaw)};
}

/// a ⊖ b: the pose of a in b's frame (inverse of compose: compose(b, between(a, b)) == a).
inline Pose2 between(const Pose2& a, const Pose2& b) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  const double dx = a.x - b.x, dy = a.y - b.y;
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle(a.yaw - b.yaw)};
}

/// The planar robot pose lifted to 3D (z = 0, rotation about +z).
inline Pose3 to_pose3(const Pose2& p) {
  Pose3 T = Pose3::Identity();
  T.translation() = Eigen::Vector3d(p.x, p.y, 0.0);
  T.linear() = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

/// Projection of a 3D pose onto the floor plane (yaw of its x axis).
inline Pose2 to_pose2(const Pose3& T) {
  const Eigen::Vector3d x_axis = T.linear().col(0);
  return {T.translation().x(), T.translation().y(), std::atan2(x_axis.y(), x_axis.x())};
}

}  // namespace texgrid::formats
