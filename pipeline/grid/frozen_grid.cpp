#include "pipeline/grid/frozen_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace texgrid::pipeline {

std::optional<formats::Rgb> OccupiedVoxel::mean_color() const {
  if (texture.color_count == 0) return std::nullopt;
  const auto mean = [&](int c) {
    return static_cast<std::uint8_t>(std::lround(static_cast<double>(texture.color_sum[c]) / texture.color_count));
  };
  return formats::Rgb{mean(0), mean(1), mean(2)};
}

FrozenGrid::FrozenGrid(double resolution, std::vector<OccupiedVoxel> occupied, std::vector<FreeVoxel> free)
    : resolution_(resolution), occupied_(std::move(occupied)), free_(std::move(free)) {
  const auto by_key = [](const auto& a, const auto& b) { return a.key < b.key; };
  if (!std::is_sorted(occupied_.begin(), occupied_.end(), by_key)) std::sort(occupied_.begin(), occupied_.end(), by_key);
  if (!std::is_sorted(free_.begin(), free_.end(), by_key)) std::sort(free_.begin(), free_.end(), by_key);
  index_.reserve(occupied_.size());
  for (std::size_t i = 0; i < occupied_.size(); ++i) {
    if (!index_.emplace(occupied_[i].key, static_cast<std::uint32_t>(i)).second) {
      throw std::invalid_argument("FrozenGrid: duplicate occupied voxel key");
    }
  }
  if (occupied_.empty()) return;
  Eigen::Vector3i lo = Eigen::Vector3i::Constant(kMaxKey + 1), hi = Eigen::Vector3i::Constant(-kMaxKey - 1);
  for (const auto& v : occupied_) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], v.key[a]);
      hi[a] = std::max(hi[a], v.key[a]);
    }
  }
  bounds_.min = lo.cast<double>() * resolution_;
  bounds_.max = (hi.cast<double>() + Eigen::Vector3d::Ones()) * resolution_;
  bounds_.empty = false;
}

std::optional<std::size_t> FrozenGrid::find(const VoxelKey& key) const {
  const auto it = index_.find(key);
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

VoxelState FrozenGrid::state(const VoxelKey& key) const {
  if (index_.count(key) != 0) return VoxelState::kOccupied;
  const auto it = std::lower_bound(free_.begin(), free_.end(), key,
                                   [](const FreeVoxel& v, const VoxelKey& k) { return v.key < k; });
  return (it != free_.end() && it->key == key) ? VoxelState::kFree : VoxelState::kUnknown;
}

std::optional<float> FrozenGrid::log_odds(const VoxelKey& key) const {
  if (const auto i = find(key)) return occupied_[*i].log_odds;
  const auto it = std::lower_bound(free_.begin(), free_.end(), key,
                                   [](const FreeVoxel& v, const VoxelKey& k) { return v.key < k; });
  if (it != free_.end() && it->key == key) return it->log_odds;
  return std::nullopt;
}

std::size_t FrozenGrid::colored_count() const {
  return static_cast<std::size_t>(std::count_if(occupied_.begin(), occupied_.end(),
                                                [](const OccupiedVoxel& v) { return v.texture.color_count > 0; }));
}

}  // namespace texgrid::pipeline
