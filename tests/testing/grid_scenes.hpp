#pragma once
// Synthetic scans for the grid tests and benchmark: an analytic box room scanned by a panoramic
// scanner (points where rays from the station meet the walls, with range noise along the ray).
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "testing/panoramic_scan.hpp"
#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"

namespace texgrid::testing {

/// An empty axis-aligned room with exact (analytic) faces and checkered walls, for ray-traced
/// scans; FurnishedVoxelRoom (floor_mesh_room.hpp) is a different scene, given voxel by voxel.
struct AnalyticBoxRoom {
  Eigen::Vector3d min{-3.025, -2.525, 0.025};
  Eigen::Vector3d max{3.025, 2.525, 2.525};

  /// Distance from `origin` along unit `dir` to the first face, and the face's axis.
  double hit_distance(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, int& axis) const {
    double best = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (dir[a] == 0.0) continue;
      const double t = ((dir[a] > 0.0 ? max[a] : min[a]) - origin[a]) / dir[a];
      if (t > 0.0 && t < best) {
        best = t;
        axis = a;
      }
    }
    return best;
  }
  /// Wall colors: a 0.5 m checker of two tones per face axis, so colors vary across voxels.
  static formats::Rgb color_at(const Eigen::Vector3d& p, int axis) {
    const int checker = (static_cast<int>(std::floor(p.x() * 2)) + static_cast<int>(std::floor(p.y() * 2)) +
                         static_cast<int>(std::floor(p.z() * 2))) & 1;
    const std::uint8_t hi = checker ? 220 : 90;
    if (axis == 0) return {hi, 40, 40};
    if (axis == 1) return {40, hi, 40};
    return {40, 40, hi};
  }
};

/// Three scanner stations inside the default AnalyticBoxRoom, shared by the grid tests.
inline const Eigen::Vector3d kRoomStations[] = {{-1.5, -1.0, 1.2}, {1.6, 1.1, 1.5}, {0.2, -0.3, 0.8}};

/// A panoramic scan of `room` from `station` in the sensor frame (T_world_sensor = translation
/// only): `n` directions on a Fibonacci sphere, range noise N(0, noise_m) along each ray.
inline formats::ColorCloud scan_room(const AnalyticBoxRoom& room, const Eigen::Vector3d& station, std::size_t n,
                                     double noise_m, std::uint64_t seed) {
  return panoramic_scan(station, n, noise_m, seed, [&room](const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
    int axis = 0;
    const double t = room.hit_distance(o, d, axis);
    return std::pair{t, AnalyticBoxRoom::color_at(o + d * t, axis)};
  });
}

inline formats::Pose3 at(const Eigen::Vector3d& station) {
  formats::Pose3 T = formats::Pose3::Identity();
  T.translation() = station;
  return T;
}

}  // namespace texgrid::testing
