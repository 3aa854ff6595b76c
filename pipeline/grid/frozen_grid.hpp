#pragma once
// The read-only textured grid every later stage consumes (floor, mesh, render, localize): plain
// data, the same whichever backend built it.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "formats/color_cloud.hpp"
#include "pipeline/grid/voxel_key.hpp"
#include "pipeline/grid/voxel_surface.hpp"

namespace texgrid::pipeline {

enum class VoxelState { kUnknown, kFree, kOccupied };

struct OccupiedVoxel {
  VoxelKey key;
  float log_odds = 0.0f;
  VoxelTexture texture;
  VoxelSurface surface;  ///< its points' position moments (count 0: none kept, e.g. an older file)

  /// Mean RGB of the points in the voxel; nullopt when no colored point fell into it.
  std::optional<formats::Rgb> mean_color() const;
  bool face_observed(Face face) const { return (texture.face_mask & face_bit(face)) != 0; }
  friend bool operator==(const OccupiedVoxel&, const OccupiedVoxel&) = default;
};

struct FreeVoxel {
  VoxelKey key;
  float log_odds = 0.0f;
  friend bool operator==(const FreeVoxel&, const FreeVoxel&) = default;
};

/// Axis-aligned box in metres (voxel corners), empty when there are no occupied voxels.
struct GridBounds {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  bool empty = true;
};

class FrozenGrid {
 public:
  FrozenGrid() = default;
  /// Sorts both lists by key; a key must not appear twice.
  FrozenGrid(double resolution, std::vector<OccupiedVoxel> occupied, std::vector<FreeVoxel> free);

  double resolution() const { return resolution_; }
  const std::vector<OccupiedVoxel>& occupied() const { return occupied_; }  ///< sorted by key
  const std::vector<FreeVoxel>& free() const { return free_; }              ///< sorted by key

  VoxelState state(const VoxelKey& key) const;
  VoxelState state_at(const Eigen::Vector3d& p_world) const { return state(key_of(p_world)); }
  /// Index into occupied(), nullopt when the voxel is not occupied.
  std::optional<std::size_t> find(const VoxelKey& key) const;
  /// Log-odds of an observed voxel (occupied or free); nullopt when unknown.
  std::optional<float> log_odds(const VoxelKey& key) const;

  VoxelKey key_of(const Eigen::Vector3d& p_world) const { return pipeline::key_of(p_world, resolution_); }
  Eigen::Vector3d center(const VoxelKey& key) const { return center_of(key, resolution_); }
  GridBounds bounds() const { return bounds_; }  ///< of the occupied voxels
  std::size_t colored_count() const;            ///< occupied voxels with a mean color

  friend bool operator==(const FrozenGrid& a, const FrozenGrid& b) {
    return a.resolution_ == b.resolution_ && a.occupied_ == b.occupied_ && a.free_ == b.free_;
  }

 private:
  double resolution_ = 0.05;
  std::vector<OccupiedVoxel> occupied_;
  std::vector<FreeVoxel> free_;
  std::unordered_map<VoxelKey, std::uint32_t, VoxelKeyHash> index_;
  GridBounds bounds_;
};

}  // namespace texgrid::pipeline
