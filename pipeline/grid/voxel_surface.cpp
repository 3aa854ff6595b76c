#include "pipeline/grid/voxel_surface.hpp"

#include "pipeline/grid/surface_patch.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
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
  return fit_pooled_surface(s, key, resolution, face_mask, min_points, {});
}

std::optional<SurfacePatch> fit_pooled_surface(const VoxelSurface& s, const VoxelKey& key, double resolution,
                                               std::uint8_t face_mask, std::uint32_t min_points,
                                               std::span<const NeighbourSurface> neighbours) {
  if (s.count == 0) return std::nullopt;
  // Pooled moments in cells of this voxel: a neighbour d voxels away has q' = q + kSteps d.
  double n = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  const auto pool = [&](const VoxelSurface& m, const VoxelKey& at) {
    if (m.count == 0) return;
    Eigen::Vector3d d, sum;
    Eigen::Matrix3d square;
    for (int a = 0; a < 3; ++a) d[a] = double(at[a] - key[a]) * VoxelSurface::kSteps, sum[a] = m.sum[a], square(a, a) = m.square[a];
    square(0, 1) = square(1, 0) = m.cross[0];
    square(0, 2) = square(2, 0) = m.cross[1];
    square(1, 2) = square(2, 1) = m.cross[2];
    n += m.count;
    first += sum + double(m.count) * d;
    second += square + d * sum.transpose() + sum * d.transpose() + double(m.count) * d * d.transpose();
  };
  pool(s, key);
  for (const NeighbourSurface& other : neighbours)
    if (other.surface != nullptr) pool(*other.surface, other.key);
  if (n < std::max<double>(min_points, 1)) return std::nullopt;
  const Eigen::Vector3d mean = first / n;
  const Eigen::Matrix3d cov = second / n - mean * mean.transpose();  // in cells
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

std::optional<SurfacePatch> surface_patch(const FrozenGrid& grid, std::size_t i) {
  const OccupiedVoxel& v = grid.occupied()[i];
  if (v.surface.count == 0) return std::nullopt;
  std::array<NeighbourSurface, 26> neighbours;
  std::size_t n = 0;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const VoxelKey k{v.key.x + dx, v.key.y + dy, v.key.z + dz};
        if (const auto j = grid.find(k)) neighbours[n++] = {k, &grid.occupied()[*j].surface};
      }
  return fit_pooled_surface(v.surface, v.key, grid.resolution(), v.texture.face_mask, 3, std::span(neighbours.data(), n));
}

}  // namespace texgrid::pipeline
