#pragma once
// The textured occupancy grid (seed paper, section III-A): 3D space cut into voxels, each with an
// occupancy belief (log-odds, OctoMap's model) and, once hit, its appearance (mean RGB of the points
// in it) and the faces from which it was seen. Two backends sit behind this interface; nothing
// outside pipeline/grid/<backend>/ sees an OctoMap or OpenVDB type.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "formats/cloud_io.hpp"
#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"
#include "formats/status.hpp"
#include "pipeline/grid/frozen_grid.hpp"

namespace texgrid::pipeline {

enum class Backend { kOpenVdb, kOctomap };
std::string to_string(Backend backend);                      ///< "openvdb" | "octomap"
Result<Backend> parse_backend(const std::string& name);      ///< kBadInput for anything else

struct GridConfig {
  double resolution = 0.05;        ///< [m] voxel edge
  double max_range = 0.0;          ///< [m] rays longer than this clear space up to it and mark no hit; <= 0: no limit
  double prob_hit = 0.7;           ///< P(occupied | hit)
  double prob_miss = 0.4;          ///< P(occupied | ray passed through)
  double clamp_min = 0.12;         ///< lower occupancy clamp (probability)
  double clamp_max = 0.97;         ///< upper occupancy clamp (probability)
  double occupied_threshold = 0.5; ///< occupied at or above this probability
  double face_min_cosine = 0.1;    ///< a face counts as seen when |ray component| along its normal exceeds this
  int threads = 0;                 ///< worker threads; 0 = all cores
  /// Rays of one scan are deduplicated in a dense bitmap over the scan's bounding box when it has
  /// at most this many voxels, otherwise by sorting (same result, slower).
  std::size_t dense_dedupe_max_voxels = std::size_t{1} << 30;
  /// Loading a map lists every voxel it holds (occupied and free, a pruned octree node counting
  /// as the voxels it stands for); a file holding more is refused before anything is allocated.
  /// 2^26 voxels (~1.5 GiB listed) is ~8,400 m^3 of known space at 5 cm.
  std::uint64_t max_loaded_voxels = std::uint64_t{1} << 26;
};

/// GridConfig's probabilities as the float log-odds both backends compute with (OctoMap's
/// arithmetic: add the update, then clamp), so both give bit-identical beliefs. hit, miss and the
/// clamps are rounded to multiples of 2^-16, so every sum is exact and sharded builds merge bit for
/// bit (clamped_shift.hpp); `occupied` is the unrounded threshold.
struct OccupancyModel {
  float hit = 0, miss = 0, clamp_min = 0, clamp_max = 0, occupied = 0;  ///< log-odds
  explicit OccupancyModel(const GridConfig& config);
  float updated(float value, bool is_hit) const {
    value += is_hit ? hit : miss;  // OctoMap: add, then clamp
    if (value < clamp_min) return clamp_min;
    if (value > clamp_max) return clamp_max;
    return value;
  }
  bool is_occupied(float log_odds) const { return log_odds >= occupied; }
};
float log_odds(double probability);

/// What one insert_scan did.
struct InsertStats {
  std::size_t points = 0;             ///< points in the cloud
  std::size_t nonfinite_skipped = 0;  ///< NaN / inf points, ignored
  std::size_t out_of_bounds = 0;      ///< points beyond the addressable key range, ignored
  std::size_t beyond_max_range = 0;   ///< points farther than max_range: clear-only rays
  std::size_t rays = 0;               ///< rays traced after merging rays into the same end voxel
  std::size_t voxels_hit = 0;         ///< voxels updated as hits (once each)
  std::size_t voxels_missed = 0;      ///< voxels updated as misses (once each)
  double seconds = 0.0;
};

class ScanUpdate;

class TexturedGrid {
 public:
  explicit TexturedGrid(const GridConfig& config);
  virtual ~TexturedGrid() = default;
  TexturedGrid(const TexturedGrid&) = delete;
  TexturedGrid& operator=(const TexturedGrid&) = delete;

  /// Integrates one scan. `cloud_in_sensor_frame` points are in the sensor frame; T_world_sensor
  /// maps them to the world, its translation is the ray origin. Every voxel is updated at most
  /// once per scan, hits win over misses. Deterministic for any thread count. `progress` gets the
  /// fraction of the scan's rays cast (after every million rays and at the end), from this thread.
  InsertStats insert_scan(const formats::ColorCloud& cloud_in_sensor_frame, const formats::Pose3& T_world_sensor,
                          const formats::ProgressFn& progress = {});

  /// The read-only map: occupied voxels with texture, free voxels, bounds.
  virtual FrozenGrid freeze() const = 0;
  /// Writes the backend's files into `mapdir` (atomically, each via formats::write_path_atomic).
  virtual Status save(const std::filesystem::path& mapdir) const = 0;
  /// File names save() writes, the one texgrid loads back first.
  virtual std::vector<std::string> file_names() const = 0;
  virtual std::size_t memory_bytes() const = 0;
  virtual Backend backend() const = 0;
  const GridConfig& config() const { return config_; }

 protected:
  /// Applies one scan's update (each key at most once, hits disjoint from misses).
  virtual void apply(const ScanUpdate& update) = 0;
  GridConfig config_;
  OccupancyModel model_;
};

std::unique_ptr<TexturedGrid> make_textured_grid(Backend backend, const GridConfig& config);

/// Loads the backend file `file` written by save() into a FrozenGrid.
Result<FrozenGrid> load_grid_file(Backend backend, const std::filesystem::path& file, const GridConfig& config);

}  // namespace texgrid::pipeline
