#include "pipeline/grid/textured_grid.hpp"

#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>

#include "pipeline/grid/clamped_shift.hpp"
#include "pipeline/grid/grid_from_voxels.hpp"
#include "pipeline/grid/octomap/octomap_grid.hpp"
#include "pipeline/grid/openvdb/openvdb_grid.hpp"
#include "pipeline/grid/scan_update.hpp"

namespace texgrid::pipeline {

std::string to_string(Backend backend) { return backend == Backend::kOpenVdb ? "openvdb" : "octomap"; }

Result<Backend> parse_backend(const std::string& name) {
  if (name == "openvdb") return Backend::kOpenVdb;
  if (name == "octomap") return Backend::kOctomap;
  return BadInput("unknown grid backend '" + name + "' (expected openvdb or octomap)");
}

// Same expression as octomap::logodds(), so both backends and OctoMap's own tools agree bit for bit.
float log_odds(double probability) { return static_cast<float>(std::log(probability / (1.0 - probability))); }

namespace {
/// log_odds(probability) rounded to the nearest multiple of 2^-16 (clamped_shift.hpp).
float quantized_log_odds(double probability) { return log_odds_of_units(log_odds_units(log_odds(probability))); }
}  // namespace

// The update and clamp values are multiples of 2^-16, so that every sum is exact and sharded
// builds merge bit for bit (clamped_shift.hpp); beliefs move by less than 2^-16 against unrounded ones.
OccupancyModel::OccupancyModel(const GridConfig& config)
    : hit(quantized_log_odds(config.prob_hit)),
      miss(quantized_log_odds(config.prob_miss)),
      clamp_min(quantized_log_odds(config.clamp_min)),
      clamp_max(quantized_log_odds(config.clamp_max)),
      occupied(log_odds(config.occupied_threshold)) {}

TexturedGrid::TexturedGrid(const GridConfig& config) : config_(config), model_(config) {}

InsertStats TexturedGrid::insert_scan(const formats::ColorCloud& cloud_in_sensor_frame,
                                      const formats::Pose3& T_world_sensor,
                                      const formats::ProgressFn& progress) {
  const auto start = std::chrono::steady_clock::now();
  tbb::task_arena arena(config_.threads > 0 ? config_.threads : tbb::task_arena::automatic);
  ScanUpdate update;
  arena.execute([&] {
    compute_scan_update(cloud_in_sensor_frame, T_world_sensor, config_, update, progress);
    apply(update);
  });
  update.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return update.stats;
}

std::unique_ptr<TexturedGrid> make_textured_grid(Backend backend, const GridConfig& config) {
  if (backend == Backend::kOpenVdb) return make_openvdb_grid(config);
  return make_octomap_grid(config);
}

std::unique_ptr<TexturedGrid> make_textured_grid_from(Backend backend, const GridConfig& config,
                                                      const std::vector<GridVoxel>& voxels) {
  if (backend == Backend::kOpenVdb) return make_openvdb_grid_from(config, voxels);
  return make_octomap_grid_from(config, voxels);
}

Result<FrozenGrid> load_grid_file(Backend backend, const std::filesystem::path& file, const GridConfig& config) {
  if (backend == Backend::kOpenVdb) return load_openvdb_file(file, config);
  return load_octomap_file(file, config);
}

}  // namespace texgrid::pipeline
