#pragma once
// A grid whose contents are given voxel by voxel (the final states of merged parts), in either
// backend: saving it writes the same bytes as a grid that reached those states by insert_scan.
#include <memory>
#include <vector>

#include "pipeline/grid/frozen_grid.hpp"
#include "pipeline/grid/textured_grid.hpp"

namespace texgrid::pipeline {

/// A voxel's final state: belief, and, once hit, what its points gave.
struct GridVoxel {
  VoxelKey key;
  float log_odds = 0.0f;
  bool hit = false;  ///< ever hit (then it has a texture and a surface, even if empty)
  VoxelTexture texture;
  VoxelSurface surface;
};

/// `voxels` sorted by key, unique.
std::unique_ptr<TexturedGrid> make_textured_grid_from(Backend backend, const GridConfig& config,
                                                      const std::vector<GridVoxel>& voxels);
// One per backend (octomap/octomap_grid.cpp, openvdb/openvdb_grid.cpp).
std::unique_ptr<TexturedGrid> make_octomap_grid_from(const GridConfig& config, const std::vector<GridVoxel>& voxels);
std::unique_ptr<TexturedGrid> make_openvdb_grid_from(const GridConfig& config, const std::vector<GridVoxel>& voxels);

}  // namespace texgrid::pipeline
