#pragma once
// The voxels' position moments (VoxelSurface) in a TexturedOcTree .ot file: a section after the
// octree's node data, which OctoMap's readers never reach (they stop at the tree's last node), so
// the file stays an OctoMap file. Layout: the line "texgrid_surfaces N\n", then N records of 52
// bytes, little endian, sorted by key: int32 x, y, z; uint32 count; uint32 sum[3], square[3],
// cross[3]. A file without the section (older texgrid) loads with no surfaces (voxel centres).
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <unordered_map>

#include "formats/status.hpp"
#include "pipeline/grid/octomap/ot_file_check.hpp"
#include "pipeline/grid/voxel_key.hpp"
#include "pipeline/grid/voxel_surface.hpp"

namespace texgrid::pipeline {

using SurfaceTable = std::unordered_map<VoxelKey, VoxelSurface, VoxelKeyHash>;

inline constexpr const char* kSurfaceSectionTag = "texgrid_surfaces";
inline constexpr std::size_t kSurfaceRecordBytes = 3 * 4 + 4 + 9 * 4;

/// Appends the section for the table's voxels with points (none: nothing is written).
void write_surface_section(std::ostream& out, const SurfaceTable& surfaces);

/// The section check_textured_ot_file found (layout.surfaces records at layout.surfaces_offset):
/// kBadInput naming the file and the record's byte offset for a key outside OctoMap's range, keys
/// out of order or repeated, or sums that no points give (VoxelSurface::plausible).
Result<SurfaceTable> read_surface_section(const std::filesystem::path& file, const OtFileLayout& layout);

}  // namespace texgrid::pipeline
