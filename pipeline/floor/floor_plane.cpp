// Floor plane: candidate layers from a histogram of voxel heights, then RANSAC + least squares.
#include "pipeline/floor/floor_plane.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>

namespace texgrid::pipeline {
namespace {

/// The lowest voxel layer (key z) holding enough voxels to be a floor, or nullopt.
std::optional<int> lowest_large_layer(const FrozenGrid& grid, const FloorRansacConfig& config) {
  std::map<int, std::size_t> layers;
  for (const auto& v : grid.occupied()) ++layers[v.key.z];
  std::size_t fullest = 0;
  for (const auto& [z, count] : layers) fullest = std::max(fullest, count);
  const auto needed = std::max(config.min_layer_voxels,
                               static_cast<std::size_t>(std::ceil(config.min_layer_fraction * static_cast<double>(fullest))));
  for (const auto& [z, count] : layers) {
    if (count >= needed) return z;
  }
  return std::nullopt;
}

struct Plane {
  Eigen::Vector3d normal, point;
  double distance(const Eigen::Vector3d& p) const { return std::abs(normal.dot(p - point)); }
};

double tilt_deg(const Eigen::Vector3d& normal) {
  return std::acos(std::clamp(std::abs(normal.z()), 0.0, 1.0)) * 180.0 / std::numbers::pi;
}

/// Best tilt-limited plane through three candidates (most inliers; the first such wins ties).
std::optional<Plane> ransac_plane(const std::vector<Eigen::Vector3d>& points, double inlier_m,
                                  const FloorRansacConfig& config) {
  std::mt19937_64 rng(config.seed);
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  std::optional<Plane> best;
  std::size_t best_inliers = 0;
  for (int it = 0; it < config.iterations; ++it) {
    const Eigen::Vector3d& a = points[pick(rng)];
    const Eigen::Vector3d& b = points[pick(rng)];
    const Eigen::Vector3d& c = points[pick(rng)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-12) continue;  // repeated or collinear sample
    n.normalize();
    if (tilt_deg(n) > config.max_tilt_deg) continue;
    const Plane plane{n, a};
    const auto inliers = static_cast<std::size_t>(
        std::count_if(points.begin(), points.end(), [&](const Eigen::Vector3d& p) { return plane.distance(p) <= inlier_m; }));
    if (inliers > best_inliers) best_inliers = inliers, best = plane;
  }
  return best;
}

}  // namespace

Result<FloorPlane> estimate_floor(const FrozenGrid& grid, const FloorRansacConfig& config) {
  if (grid.occupied().empty()) return StageFailed("floor: the grid has no occupied voxels, so no floor to find");
  const auto layer = lowest_large_layer(grid, config);
  if (!layer) return StageFailed(fmt::format("floor: no voxel layer holds {} or more voxels", config.min_layer_voxels));
  std::vector<Eigen::Vector3d> candidates;
  for (const auto& v : grid.occupied()) {
    if (std::abs(v.key.z - *layer) <= 1) candidates.push_back(grid.center(v.key));
  }
  const double inlier_m = config.inlier_voxels * grid.resolution();
  const auto plane = ransac_plane(candidates, inlier_m, config);
  if (!plane) return StageFailed(fmt::format("floor: no plane within {} deg of horizontal near z = {:.3f} m",
                                             config.max_tilt_deg, grid.center({0, 0, *layer}).z()));
  // Least-squares refit (smallest principal axis of the inliers).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> inliers;
  for (const auto& p : candidates) {
    if (plane->distance(p) <= inlier_m) inliers.push_back(p), mean += p;
  }
  mean /= static_cast<double>(inliers.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : inliers) covariance += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  Eigen::Vector3d normal = eigen.eigenvectors().col(0);
  if (normal.z() < 0) normal = -normal;
  if (inliers.size() < 3 || tilt_deg(normal) > config.max_tilt_deg) normal = plane->normal.z() < 0 ? -plane->normal : plane->normal;

  FloorPlane floor;
  floor.z = mean.z() + 0.5 * grid.resolution();
  floor.normal = normal;
  floor.tilt_deg = tilt_deg(normal);
  floor.inliers = inliers.size();
  floor.candidates = candidates.size();
  return floor;
}

}  // namespace texgrid::pipeline
