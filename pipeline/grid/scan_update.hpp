#pragma once
// One scan turned into voxel updates, backend-independent: every backend applies the same sets,
// so OctoMap and OpenVDB maps agree voxel for voxel.
#include <tbb/enumerable_thread_specific.h>

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"
#include "pipeline/grid/key_table.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "pipeline/grid/voxel_key.hpp"

namespace texgrid::pipeline {

struct HitVoxel {
  VoxelKey key;
  VoxelTexture texture;  ///< what this scan's points contribute (color sum, count, seen faces)
  VoxelSurface surface;  ///< and their positions' moments
};

/// What compute_scan_update keeps between the scans of one ScanUpdate: its buffers, so that a
/// scan reuses the previous scan's pages instead of faulting in fresh ones.
struct ScanScratch {
  std::vector<VoxelKey> keys;            ///< end voxel per point
  std::vector<std::uint8_t> kinds;       ///< what each point is
  KeyTable hit_rows, clear_rows;         ///< distinct end voxels, numbered in point order
  std::vector<HitVoxel> unsorted_hits;   ///< in order of first point
  std::vector<std::pair<std::uint64_t, std::uint32_t>> hit_order;  ///< (packed key, row), sorted
  std::vector<Eigen::Vector3d> targets;  ///< one ray end per distinct end voxel
  std::vector<std::uint64_t> bitmap;     ///< the crossed voxels of the rays' box
  tbb::enumerable_thread_specific<std::vector<std::uint64_t>> thread_bitmaps;
  std::vector<std::vector<VoxelBlock>> slabs;  ///< the crossed blocks per x slab of blocks
};

class ScanUpdate {
 public:
  std::vector<HitVoxel> hits;    ///< sorted by key, unique
  std::vector<VoxelBlock> misses;  ///< sorted by origin, none empty, disjoint from hits
  InsertStats stats;
  ScanScratch scratch;  ///< reused by the next compute_scan_update into this update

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
