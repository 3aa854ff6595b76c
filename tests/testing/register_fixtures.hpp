#pragma once
// Synthetic room-like scenes for the registration tests and benchmark: a furnished box room,
// sampled on its surfaces, seen from scanner stations within a range (no occlusion), with noise.
#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"

namespace texgrid::test {

/// Surface points of axis-aligned boxes (faces facing inward for the room, outward for furniture).
inline void sample_box(formats::ColorCloud& cloud, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, float step,
                       formats::Rgb color, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> jitter(-0.3F * step, 0.3F * step);
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    for (const float side : {lo[axis], hi[axis]})
      for (float u = lo[a]; u <= hi[a]; u += step)
        for (float v = lo[b]; v <= hi[b]; v += step) {
          Eigen::Vector3f p;
          p[axis] = side;
          p[a] = std::clamp(u + jitter(rng), lo[a], hi[a]);
          p[b] = std::clamp(v + jitter(rng), lo[b], hi[b]);
          cloud.points.push_back(p);
          cloud.colors.push_back(color);
        }
  }
}

/// A 10 x 7 x 3 m room with pillars, a table, a shelf and a slanted panel: enough structure that
/// every axis is constrained. World frame, z up.
inline formats::ColorCloud make_room(float step = 0.05F, std::uint64_t seed = 7) {
  std::mt19937_64 rng(seed);
  formats::ColorCloud room;
  sample_box(room, {0, 0, 0}, {10, 7, 3}, step, {200, 200, 190}, rng);
  sample_box(room, {2.5F, 2.0F, 0}, {3.0F, 2.6F, 3}, step, {180, 60, 60}, rng);
  sample_box(room, {7.0F, 4.5F, 0}, {7.7F, 5.0F, 3}, step, {60, 180, 60}, rng);
  sample_box(room, {5.0F, 1.2F, 0.7F}, {6.4F, 2.0F, 0.78F}, step, {120, 80, 40}, rng);
  sample_box(room, {0.0F, 5.8F, 0}, {3.5F, 7.0F, 1.9F}, step, {60, 60, 180}, rng);
  sample_box(room, {8.8F, 0.5F, 0}, {10.0F, 1.5F, 1.2F}, step, {160, 160, 40}, rng);
  // a slanted panel (breaks the box symmetry)
  for (float u = 0; u <= 1.6F; u += step)
    for (float v = 0; v <= 1.2F; v += step) {
      room.points.emplace_back(4.0F + 0.8F * u, 4.5F + 0.6F * u, 0.3F + v);
      room.colors.push_back({90, 160, 160});
    }
  return room;
}

/// The room seen from a station: points within range of it, in scanner coordinates, with noise.
inline formats::ColorCloud view_from(const formats::ColorCloud& world, const formats::Pose3& T_world_scanner,
                                     double range_m, double noise_m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> noise(0.0F, static_cast<float>(noise_m));
  const Eigen::Isometry3f T_scanner_world = T_world_scanner.inverse().cast<float>();
  const Eigen::Vector3f origin = T_world_scanner.translation().cast<float>();
  formats::ColorCloud out;
  for (std::size_t i = 0; i < world.size(); ++i) {
    if ((world.points[i] - origin).norm() > range_m) continue;
    out.points.push_back(T_scanner_world * world.points[i] + Eigen::Vector3f(noise(rng), noise(rng), noise(rng)));
    out.colors.push_back(world.colors[i]);
  }
  return out;
}

inline formats::Pose3 station(double x, double y, double z, double yaw_rad) {
  formats::Pose3 T = formats::Pose3::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

/// A pose error: translation [m] and rotation [rad] of A^-1 B.
struct PoseError {
  double translation_m = 0.0, rotation_rad = 0.0;
};
inline PoseError pose_error(const formats::Pose3& A, const formats::Pose3& B) {
  const formats::Pose3 D = A.inverse() * B;
  return {D.translation().norm(), Eigen::AngleAxisd(D.linear()).angle()};
}

}  // namespace texgrid::test
