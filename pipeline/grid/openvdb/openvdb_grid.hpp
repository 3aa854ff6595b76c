#pragma once
// OpenVDB backend of TexturedGrid. This header exposes no OpenVDB type.
// save() writes grid.vdb with four named grids in index space = texgrid voxel keys:
//   log_odds (FloatGrid, active = observed), color_sum (Vec3IGrid), color_count (Int32Grid),
//   face_mask (Int32Grid, bit i = Face i), the hit voxels' position moments (VoxelSurface):
//   point_count (Int32Grid), position_sum, position_square, position_cross (Vec3IGrid), and file
//   metadata: texgrid_resolution, prob_hit, prob_miss, clamp_min, clamp_max, occupied_threshold.
//   A file without the position grids (older texgrid) loads with no surfaces (voxel centres).
#include <filesystem>
#include <memory>

#include "pipeline/grid/textured_grid.hpp"

namespace texgrid::pipeline {

inline constexpr const char* kOpenVdbFile = "grid.vdb";

std::unique_ptr<TexturedGrid> make_openvdb_grid(const GridConfig& config);
/// Reads a grid.vdb file; kBadInput naming the file and the missing grid when it is not one of ours.
Result<FrozenGrid> load_openvdb_file(const std::filesystem::path& file, const GridConfig& config);

}  // namespace texgrid::pipeline
