#include "pipeline/grid/voxel_surface.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace texgrid::pipeline {

std::array<std::uint32_t, 3> VoxelSurface::offset_of(const Eigen::Vector3d& p_world, const VoxelKey& key,
                                                     double resolution) {
  std::array<std::uint32_t, 3> q{};
  for (int a = 0; a < 3; ++a) {
    const double cell = std::floor((p_world[a] / resolution - key[a]) * kSteps);
    q[a] = static_cast<std::uint32_t>(std::clamp(cell, 0.0, double(kSteps - 1)));
  }
  return q;
}

bool VoxelSurface::plausible() const {
  if (count > kMaxPoints) return false;
  const std::uint64_t n = count, top = kSteps - 1;
  for (int a = 0; a < 3; ++a) {
    if (sum[a] > n * top || square[a] > n * top * top || cross[a] > n * top * top) return false;
  }
  return true;
}

Eigen::Vector3d surface_point(const VoxelSurface& s, const VoxelKey& key, double resolution) {
  if (s.count == 0) return center_of(key, resolution);
  Eigen::Vector3d p;
  for (int a = 0; a < 3; ++a) p[a] = (key[a] + (double(s.sum[a]) / s.count + 0.5) / VoxelSurface::kSteps) * resolution;
  return p;
}

std::optional<SurfacePatch> fit_surface(const VoxelSurface& s, const VoxelKey& key, double resolution,
                                        std::uint8_t face_mask, std::uint32_t min_points) {
  if (s.count < std::max<std::uint32_t>(min_points, 1)) return std::nullopt;
  const double n = s.count;
  Eigen::Vector3d mean;
  for (int a = 0; a < 3; ++a) mean[a] = s.sum[a] / n;
  Eigen::Matrix3d cov;  // in cells
  for (int a = 0; a < 3; ++a) cov(a, a) = s.square[a] / n - mean[a] * mean[a];
  cov(0, 1) = cov(1, 0) = s.cross[0] / n - mean[0] * mean[1];
  cov(0, 2) = cov(2, 0) = s.cross[1] / n - mean[0] * mean[2];
  cov(1, 2) = cov(2, 1) = s.cross[2] / n - mean[1] * mean[2];
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // eigenvalues ascending
  const double min_spread = 0.05 * VoxelSurface::kSteps;
  if (eig.info() != Eigen::Success || !(eig.eigenvalues()[1] > min_spread * min_spread)) return std::nullopt;
  SurfacePatch patch;
  patch.point = surface_point(s, key, resolution);
  patch.normal = eig.eigenvectors().col(0).normalized();
  patch.thickness = std::sqrt(std::max(0.0, eig.eigenvalues()[0])) * resolution / VoxelSurface::kSteps;
  // The faces seen point towards the sensors that saw the surface (faces_seen).
  Eigen::Vector3d towards_sensors = Eigen::Vector3d::Zero();
  for (int axis = 0; axis < 3; ++axis) {
    if (face_mask & (1u << (2 * axis))) towards_sensors[axis] += 1.0;
    if (face_mask & (1u << (2 * axis + 1))) towards_sensors[axis] -= 1.0;
  }
  if (patch.normal.dot(towards_sensors) < 0.0) patch.normal = -patch.normal;
  int axis = 0;  // the face direction nearest the normal: seen from both of its sides?
  for (int a = 1; a < 3; ++a)
    if (std::abs(patch.normal[a]) > std::abs(patch.normal[axis])) axis = a;
  patch.both_sides = (face_mask >> (2 * axis) & 3u) == 3u;
  return patch;
}

}  // namespace texgrid::pipeline
