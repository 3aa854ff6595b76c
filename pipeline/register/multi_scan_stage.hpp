#pragma once
// Internal to register_scans (multi_scan.cpp, global_refinement.cpp): the registration's working
// state, shared by the map-growing steps and the global refinement.
#include <chrono>
#include <memory>
#include <vector>

#include "pipeline/register/cloud_metrics.hpp"
#include "pipeline/register/gicp.hpp"
#include "pipeline/register/registration.hpp"

namespace texgrid::pipeline::multi_scan {

struct Stage {
  const std::vector<ScanInput>& inputs;
  const RegistrationConfig& config;
  std::vector<PreparedCloud> clouds;  ///< preprocessed and prepared for every level once, scanner frame
  std::vector<formats::ColorCloud> coarse;  ///< thinned for overlap estimates, scanner frame
  RegistrationReport report;
  /// Over `coarse`, for searches up to overlap_radius_m: built once, asked by every pair.
  std::vector<std::shared_ptr<const detail::NeighborGrid>> coarse_grids = {};
  /// Per level: the registered scans merged in the order they were added (grow_map), so that the
  /// growing map merges each scan once. Their poses stay as they are until refine_globally.
  std::vector<detail::LevelMerger> map = {};
};

double seconds_since(std::chrono::steady_clock::time_point start);
/// Symmetric overlap of scans i and j at their current poses: the larger of the two directed fractions.
double pair_overlap(const Stage& s, std::size_t i, std::size_t j);

/// Step 4: the overlapping registered pairs aligned again from the current poses, then one pose
/// graph over them.
void refine_globally(Stage& s);
/// Step 5: every registered scan's final fitness and RMSE against all the others.
void final_figures(Stage& s);

}  // namespace texgrid::pipeline::multi_scan
