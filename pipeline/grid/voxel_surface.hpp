#pragma once
// Where the surface lies inside a voxel: the first and second moments of its points' positions,
// quantized to 1/256 of the voxel, so sums from many scans merge exactly (integers, like the color
// sums) and round-trip through every file losslessly. The mean is the surface's point, the
// eigenvector of the smallest covariance eigenvalue its normal (a least-squares plane fit, as in
// Hoppe et al. 1992, "Surface reconstruction from unorganized points", section 3.2).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>

#include "pipeline/grid/voxel_key.hpp"

namespace texgrid::pipeline {

struct VoxelSurface {
  /// Positions are cell offsets q in [0, kSteps) per axis inside the voxel, standing for the
  /// voxel-relative coordinate (q + 0.5) / kSteps: 0.2 mm at 5 cm voxels.
  static constexpr std::uint32_t kSteps = 256;
  /// Past this many points the mean and normal no longer change visibly; stopping there keeps every
  /// moment within a signed 32-bit integer in every backend (255^2 * 2^15 < 2^31).
  static constexpr std::uint32_t kMaxPoints = 1u << 15;

  std::uint32_t count = 0;                ///< points summed
  std::array<std::uint32_t, 3> sum{};     ///< sum of q_x, q_y, q_z
  std::array<std::uint32_t, 3> square{};  ///< sum of q_x^2, q_y^2, q_z^2
  std::array<std::uint32_t, 3> cross{};   ///< sum of q_x q_y, q_x q_z, q_y q_z

  /// The quantized offset of a world point inside voxel `key` (clamped into the voxel).
  static std::array<std::uint32_t, 3> offset_of(const Eigen::Vector3d& p_world, const VoxelKey& key, double resolution);
  void add_point(const std::array<std::uint32_t, 3>& q) {
    if (count == kMaxPoints) return;
    ++count;
    for (int a = 0; a < 3; ++a) sum[a] += q[a], square[a] += q[a] * q[a];
    cross[0] += q[0] * q[1], cross[1] += q[0] * q[2], cross[2] += q[1] * q[2];
  }
  /// Adds one scan's sums; a scan that would pass kMaxPoints is left out whole (as the colors).
  void add(const VoxelSurface& scan) {
    if (scan.count == 0 || count + scan.count > kMaxPoints) return;
    count += scan.count;
    for (int a = 0; a < 3; ++a) sum[a] += scan.sum[a], square[a] += scan.square[a], cross[a] += scan.cross[a];
  }
  /// Whether the sums are ones that points can give (count <= kMaxPoints, sums within count
  /// times their largest term): what a file reader checks.
  bool plausible() const;
  friend bool operator==(const VoxelSurface&, const VoxelSurface&) = default;
};

/// A voxel's surface in the world frame.
struct SurfacePatch {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< [m] mean of the points
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(); ///< unit; turned towards the faces seen while mapping
  double thickness = 0.0;  ///< [m] standard deviation of the points along the normal
  bool both_sides = false; ///< seen from both sides of the plane (a thin wall): no front to turn to
};

/// The mean of the voxel's points, or its centre when none were summed.
Eigen::Vector3d surface_point(const VoxelSurface& surface, const VoxelKey& key, double resolution);

/// The plane fit of a voxel's points: nullopt with fewer than `min_points` points or when they do
/// not span a plane (their two largest covariance eigenvalues are not both above (0.05 voxel)^2,
/// e.g. points on a line). `face_mask` (the faces seen) orients the normal towards the sensors.
std::optional<SurfacePatch> fit_surface(const VoxelSurface& surface, const VoxelKey& key, double resolution,
                                        std::uint8_t face_mask, std::uint32_t min_points = 3);

}  // namespace texgrid::pipeline
