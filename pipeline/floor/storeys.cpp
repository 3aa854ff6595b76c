#include "pipeline/floor/storeys.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace texgrid::pipeline {

FloorTopProfile floor_top_profile(const FrozenGrid& grid) {
  FloorTopProfile profile;
  if (grid.occupied().empty()) return profile;
  int lo = std::numeric_limits<int>::max(), hi = std::numeric_limits<int>::min();
  for (const auto& v : grid.occupied()) lo = std::min(lo, v.key.z), hi = std::max(hi, v.key.z);
  profile.first_layer = lo;
  profile.voxels.assign(static_cast<std::size_t>(hi - lo + 1), 0);
  for (const auto& v : grid.occupied()) {
    VoxelKey above = v.key;
    ++above.z;
    if (grid.state(above) == VoxelState::kFree) ++profile.voxels[static_cast<std::size_t>(v.key.z - lo)];
  }
  return profile;
}

std::vector<StoreyFloor> find_storeys(const FrozenGrid& grid, const StoreyConfig& config) {
  const FloorTopProfile profile = floor_top_profile(grid);
  const std::size_t n = profile.voxels.size();
  if (n == 0) return {};
  const double voxel = grid.resolution(), cell_area = voxel * voxel;
  // A surface on a voxel boundary fills two layers: the area of a layer counts its neighbours too.
  std::vector<std::size_t> area(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i == 0 ? 0 : i - 1; j <= std::min(n - 1, i + 1); ++j) area[i] += profile.voxels[j];
  }
  const std::size_t largest = *std::max_element(area.begin(), area.end());
  const double min_voxels = std::max(config.min_area_m2 / cell_area, config.min_area_fraction * double(largest));
  const auto reach = static_cast<std::size_t>(std::max(1.0, std::floor(config.min_separation_m / voxel)));
  std::vector<StoreyFloor> storeys;
  for (std::size_t i = 0; i < n; ++i) {
    if (area[i] == 0 || double(area[i]) < min_voxels) continue;
    bool peak = true;
    for (std::size_t j = i >= reach ? i - reach : 0; j <= std::min(n - 1, i + reach) && peak; ++j)
      peak = j == i || (j < i ? area[j] < area[i] : area[j] <= area[i]);
    if (!peak) continue;
    double weighted_top = 0.0, weight = 0.0;
    for (std::size_t j = i == 0 ? 0 : i - 1; j <= std::min(n - 1, i + 1); ++j) {
      const double layer_top = (profile.first_layer + static_cast<int>(j) + 1) * voxel;
      weighted_top += layer_top * double(profile.voxels[j]);
      weight += double(profile.voxels[j]);
    }
    storeys.push_back({weighted_top / weight, weight * cell_area});
  }
  return storeys;
}

}  // namespace texgrid::pipeline
