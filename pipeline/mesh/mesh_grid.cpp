// From a FrozenGrid (either backend) to the meshers' voxel set.
#include <fmt/format.h>

#include "pipeline/mesh/voxel_mesher.hpp"

namespace texgrid::pipeline {

Result<MeshStyle> parse_mesh_style(const std::string& name) {
  if (name == "blocks") return MeshStyle::kBlocks;
  if (name == "smooth") return MeshStyle::kSmooth;
  return Error{ErrorCode::kUsage, fmt::format("mesh style must be 'blocks' or 'smooth', got '{}'", name)};
}

VoxelSet voxel_set_of(const FrozenGrid& grid, formats::Rgb uncolored) {
  VoxelSet set;
  set.resolution = grid.resolution();
  set.origin = Eigen::Vector3d::Zero();  // voxel_key.hpp: key k spans [k, k + 1) * resolution
  set.voxels.reserve(grid.occupied().size());
  for (const auto& v : grid.occupied()) {
    set.voxels.push_back({v.key, v.mean_color().value_or(uncolored)});
  }
  return set;
}

MeshResult mesh_grid(const FrozenGrid& grid, const MeshConfig& config) {
  const VoxelSet set = voxel_set_of(grid, config.uncolored);
  return config.style == MeshStyle::kBlocks ? mesh_blocks(set, config.blocks) : mesh_smooth(set, config.smooth);
}

}  // namespace texgrid::pipeline
