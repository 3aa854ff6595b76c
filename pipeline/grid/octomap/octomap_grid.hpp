#pragma once
// OctoMap backend of TexturedGrid. This header exposes no OctoMap type.
// save() writes three files:
//   grid_textured.ot  TexturedOcTree (own type id "TexturedOcTree": log-odds, color sum + count,
//                     face mask per voxel) -- lossless; readable by texgrid and by any OctoMap
//                     program linking texgrid_grid (registered with AbstractOcTree's factory);
//                     after the tree, the hit voxels' position moments (ot_surface_section.hpp).
//   grid.ot           a stock octomap::ColorOcTree (occupancy + mean color) that Debian's
//                     octomap-tools (convert_octree) and octovis open; voxels never colored are
//                     white there, ColorOcTree's own convention.
//   grid.bt           a stock octomap::OcTree, occupancy only (binary, maximum-likelihood).
#include <filesystem>
#include <memory>

#include "pipeline/grid/textured_grid.hpp"

namespace texgrid::pipeline {

inline constexpr const char* kOctomapTexturedFile = "grid_textured.ot";
inline constexpr const char* kOctomapColorFile = "grid.ot";
inline constexpr const char* kOctomapBinaryFile = "grid.bt";

std::unique_ptr<TexturedGrid> make_octomap_grid(const GridConfig& config);
/// Reads a grid_textured.ot file; kBadInput naming the file when it is missing or not a TexturedOcTree.
Result<FrozenGrid> load_octomap_file(const std::filesystem::path& file, const GridConfig& config);

}  // namespace texgrid::pipeline
