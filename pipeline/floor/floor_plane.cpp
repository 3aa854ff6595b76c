// Floor plane: candidate layers from a histogram of voxel heights, then RANSAC + least squares.
#include "pipeline/floor/floor_plane.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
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

double LocalFloor::surface_at(const VoxelKey& key) const {
  const int tx = static_cast<int>(std::floor(static_cast<double>(key.x) / tile_voxels)) - first_tile.x();
  const int ty = static_cast<int>(std::floor(static_cast<double>(key.y) / tile_voxels)) - first_tile.y();
  return surface_z[static_cast<std::size_t>(std::clamp(ty, 0, height - 1)) * width + std::clamp(tx, 0, width - 1)];
}

LocalFloor estimate_local_floor(const FrozenGrid& grid, double floor_z, const LocalFloorConfig& config) {
  LocalFloor local;
  const double res = grid.resolution();
  local.tile_voxels = std::max(1, static_cast<int>(std::lround(config.tile_m / res)));
  const int lowest = static_cast<int>(std::floor(floor_z / res)) - 2;
  const int layers = std::max(0, static_cast<int>(std::ceil(config.max_rise_m / res))) + 3;
  const auto tile_of = [&](const VoxelKey& k) {
    return Eigen::Vector2i(static_cast<int>(std::floor(static_cast<double>(k.x) / local.tile_voxels)),
                           static_cast<int>(std::floor(static_cast<double>(k.y) / local.tile_voxels)));
  };
  Eigen::Vector2i lo = Eigen::Vector2i::Constant(std::numeric_limits<int>::max()), hi = -lo;
  for (const auto& v : grid.occupied()) lo = lo.cwiseMin(tile_of(v.key)), hi = hi.cwiseMax(tile_of(v.key));
  if (grid.occupied().empty()) lo = hi = Eigen::Vector2i::Zero();
  local.first_tile = lo;
  local.width = hi.x() - lo.x() + 1, local.height = hi.y() - lo.y() + 1;
  const std::size_t tiles = static_cast<std::size_t>(local.width) * local.height;
  local.surface_z.assign(tiles, static_cast<float>(floor_z));
  if (config.max_rise_m <= 0.0) return local;
  std::vector<std::size_t> counts(tiles * layers, 0);
  for (const auto& v : grid.occupied()) {
    const int layer = v.key.z - lowest;
    if (layer < 0 || layer >= layers || grid.state({v.key.x, v.key.y, v.key.z + 1}) == VoxelState::kOccupied) continue;
    const Eigen::Vector2i t = tile_of(v.key) - lo;
    ++counts[(static_cast<std::size_t>(t.y()) * local.width + t.x()) * layers + layer];
  }
  for (std::size_t t = 0; t < tiles; ++t) {
    const std::size_t* c = &counts[t * layers];
    const std::size_t fullest = *std::max_element(c, c + layers);
    const auto dense = [&](int l) { return l >= 0 && c[l] >= config.min_voxels && c[l] >= config.dense_share * fullest; };
    for (int l = layers - 1; l >= 0; --l) {
      if (!dense(l)) continue;
      const double surface = (lowest + l + (dense(l - 1) ? 0 : 1)) * res;
      if (surface > floor_z + 1e-6) {
        local.surface_z[t] = static_cast<float>(std::min(surface, floor_z + config.max_rise_m));
        ++local.raised_tiles;
      }
      break;
    }
  }
  return local;
}

}  // namespace texgrid::pipeline
