#pragma once
// One shard's contribution to a grid (a contiguous run of the scans, optionally only the voxels of
// some spatial tiles), and merging contributions into the voxels one process building from all
// scans gets, exactly: the belief as a clamped shift per voxel (clamped_shift.hpp), colour and
// surface sums with counts, faces ORed.
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"
#include "formats/status.hpp"
#include "pipeline/grid/clamped_shift.hpp"
#include "pipeline/grid/grid_from_voxels.hpp"
#include "pipeline/grid/map_dir.hpp"
#include "pipeline/grid/textured_grid.hpp"

namespace texgrid::pipeline {

/// The tiles a shard keeps: space cut into cubes of `tile_voxels` voxels a side, cube (i, j, k)
/// dealt to one of `count` tile shards by a hash of its coordinates. tile_voxels 0: no tiling.
struct TileScope {
  std::int32_t tile_voxels = 0;
  std::uint32_t index = 0, count = 1;  ///< this shard's tile group, of count
  bool contains(const VoxelKey& key) const;
  friend bool operator==(const TileScope&, const TileScope&) = default;
};

struct PartVoxel {
  VoxelKey key;
  ClampedShift occupancy;  ///< the part's scans' updates, in scan order
  bool hit = false;        ///< hit by one of the part's scans
  /// A colour or surface sum stopped at its cap (VoxelTexture::kMaxColorCount,
  /// VoxelSurface::kMaxPoints): merged sums may then differ from a single build's.
  bool capped = false;
  VoxelTexture texture;
  VoxelSurface surface;
};

struct GridPart {
  GridConfig config;  ///< resolution, max_range, the probabilities, face_min_cosine
  std::uint64_t scan_begin = 0, scan_end = 0, scan_count = 0;  ///< scans [begin, end) of scan_count
  TileScope tiles;
  std::vector<MapInput> inputs;  ///< the scan set file, then this part's scan files in order
  std::vector<PartVoxel> voxels; ///< sorted by key, unique
};

/// Scans [begin, end) of `count` for shard `index` (0-based) of `shards`: contiguous, in order.
std::pair<std::uint64_t, std::uint64_t> shard_scan_range(std::uint64_t count, std::uint64_t index, std::uint64_t shards);

/// Accumulates scans into a part, the way TexturedGrid::insert_scan does into a grid.
class GridPartBuilder {
 public:
  GridPartBuilder(const GridConfig& config, const TileScope& tiles);
  InsertStats insert_scan(const formats::ColorCloud& cloud_in_sensor_frame, const formats::Pose3& T_world_sensor,
                          const formats::ProgressFn& progress = {});
  /// The voxels so far, sorted by key.
  std::vector<PartVoxel> voxels() const;
  std::size_t voxel_count() const { return voxels_.size(); }
  std::size_t memory_bytes() const;

 private:
  PartVoxel& at(const VoxelKey& key);
  GridConfig config_;
  TileScope tiles_;
  ClampedShift hit_, miss_;
  std::unordered_map<VoxelKey, PartVoxel, VoxelKeyHash> voxels_;
};

struct MergedGrid {
  GridConfig config;
  std::vector<MapInput> inputs;  ///< the scan set file, then every scan file in order
  std::vector<GridVoxel> voxels; ///< sorted by key
  std::size_t capped = 0;        ///< voxels whose sums reached a cap (not guaranteed exact)
};

/// Merges parts that together cover every scan of one scan set once, for every tile group of one
/// tiling: the same config, scan count and scan set file in all. kBadInput naming the part
/// (`names[i]` for parts[i]) otherwise: a gap, an overlap, a different config or scan set.
Result<MergedGrid> merge_grid_parts(const std::vector<GridPart>& parts, const std::vector<std::string>& names);

}  // namespace texgrid::pipeline
