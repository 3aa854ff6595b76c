#pragma once
// Key -> voxel lookup shared by the meshers (internal to pipeline/mesh).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>

#include "formats/voxel_key.hpp"
#include "pipeline/mesh/colored_mesh.hpp"

namespace texgrid::pipeline::mesh_detail {

using KeyHash = formats::VoxelKeyHash;

/// Index of each voxel of a VoxelSet by key. The set must outlive the index.
class VoxelIndex {
 public:
  explicit VoxelIndex(const VoxelSet& set) : set_(set) {
    map_.reserve(set.voxels.size() * 2);
    for (std::size_t i = 0; i < set.voxels.size(); ++i) map_.emplace(set.voxels[i].key, i);
  }
  bool occupied(const formats::VoxelKey& key) const { return map_.count(key) != 0; }
  std::optional<std::size_t> find(const formats::VoxelKey& key) const {
    const auto it = map_.find(key);
    if (it == map_.end()) return std::nullopt;
    return it->second;
  }
  const VoxelSet& set() const { return set_; }

 private:
  const VoxelSet& set_;
  std::unordered_map<formats::VoxelKey, std::size_t, KeyHash> map_;
};

}  // namespace texgrid::pipeline::mesh_detail
