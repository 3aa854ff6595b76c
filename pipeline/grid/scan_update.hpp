#pragma once
// One scan turned into voxel updates, backend-independent: every backend applies the same sets,
// so OctoMap and OpenVDB maps agree voxel for voxel.
#include <vector>

#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "pipeline/grid/voxel_key.hpp"

namespace texgrid::pipeline {

struct HitVoxel {
  VoxelKey key;
  VoxelTexture texture;  ///< what this scan's points contribute (color sum, count, seen faces)
  VoxelSurface surface;  ///< and their positions' moments
};

class ScanUpdate {
 public:
  std::vector<HitVoxel> hits;    ///< sorted by key, unique
  std::vector<VoxelBlock> misses;  ///< sorted by origin, none empty, disjoint from hits
  InsertStats stats;

  /// Every miss, sorted by key.
  std::vector<VoxelKey> miss_keys() const;
};

/// Steps of one scan: each finite point is a hit at its voxel; each ray from the sensor
/// origin to a hit voxel's centre (one ray per distinct end voxel) marks the voxels it crosses as
/// misses; a point beyond max_range gives a clear-only ray cut at max_range. Parallel (TBB),
/// deterministic. Fills `update` (its previous contents are dropped; vector capacity is reused).
/// `progress` gets the fraction of rays cast, after every million rays and at the end.
void compute_scan_update(const formats::ColorCloud& cloud_in_sensor_frame, const formats::Pose3& T_world_sensor,
                         const GridConfig& config, ScanUpdate& update, const formats::ProgressFn& progress = {});
inline ScanUpdate compute_scan_update(const formats::ColorCloud& cloud_in_sensor_frame,
                                      const formats::Pose3& T_world_sensor, const GridConfig& config,
                                      const formats::ProgressFn& progress = {}) {
  ScanUpdate update;
  compute_scan_update(cloud_in_sensor_frame, T_world_sensor, config, update, progress);
  return update;
}

}  // namespace texgrid::pipeline
