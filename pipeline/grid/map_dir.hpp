#pragma once
// MAPDIR: the built map on disk (design.md). map.yaml says which backend wrote it, with what
// parameters, from which inputs; the backend files hold the grid; voxels.ply is a quick look.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "formats/color_cloud.hpp"
#include "formats/status.hpp"
#include "pipeline/grid/frozen_grid.hpp"
#include "pipeline/grid/textured_grid.hpp"

namespace texgrid::pipeline {

inline constexpr const char* kMapYaml = "map.yaml";
inline constexpr const char* kVoxelsPly = "voxels.ply";

struct MapInput {
  std::filesystem::path path;  ///< as given (scans.yaml and every scan file)
  std::string fnv1a64;         ///< FNV-1a 64 of the file's bytes, 16 hex digits
};

/// What map.yaml holds besides the grid.
struct MapInfo {
  Backend backend = Backend::kOpenVdb;
  GridConfig config;                ///< resolution, max_range and occupancy parameters used
  std::vector<std::string> files;   ///< backend files, the one texgrid loads first
  std::vector<MapInput> inputs;
  std::size_t occupied = 0, free = 0, colored = 0;
};

/// FNV-1a 64-bit hash of a file's bytes as 16 lowercase hex digits; kBadInput when unreadable.
Result<std::string> fnv1a64_file(const std::filesystem::path& path);

/// Occupied voxel centres with their mean colors (voxels never colored: mid gray, 128).
formats::ColorCloud voxel_centres(const FrozenGrid& grid);

/// Writes the backend files, voxels.ply and finally map.yaml into `mapdir` (created if missing),
/// each atomically. Errors name the file.
Status write_map(const std::filesystem::path& mapdir, const TexturedGrid& grid, const FrozenGrid& frozen,
                 const std::vector<MapInput>& inputs);

/// Reads MAPDIR/map.yaml; errors name the file, the line and the field.
Result<MapInfo> read_map_info(const std::filesystem::path& mapdir);

/// Loads the map any later stage uses, whichever backend wrote it.
Result<FrozenGrid> load_map(const std::filesystem::path& mapdir);
inline Result<FrozenGrid> load_frozen_grid(const std::filesystem::path& mapdir) { return load_map(mapdir); }

}  // namespace texgrid::pipeline
