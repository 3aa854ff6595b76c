#pragma once
// Internal to register_scans (multi_scan.cpp, global_refinement.cpp): the registration's working
// state, shared by the map-growing steps and the global refinement.
#include <chrono>
#include <memory>
#include <utility>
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

/// Step 1: every scan (those `needed` marks; all when it is empty) preprocessed and prepared, its
/// outcome entry and initial pose appended. A scan that fails fails the run (kStageFailed) unless
/// allow_partial.
Status prepare_stage(Stage& s, std::vector<formats::Pose3>& initial, const std::vector<bool>& needed = {});
/// Steps 2-3: the scans added to the growing map along the maximum spanning tree of overlap.
Status grow_map(Stage& s, const std::vector<formats::Pose3>& initial, const formats::ProgressFn& progress);

/// Step 4's pairs (i target, j source; i < j) of the registered scans at their current poses.
std::vector<std::pair<std::size_t, std::size_t>> graph_pairs(const Stage& s);
/// Step 4's alignment of one pair from the current poses (needs scans i and j prepared).
PairOutcome align_graph_pair(const Stage& s, std::size_t i, std::size_t j);
/// Step 4's pose graph over the aligned pairs (graph_pairs' order); the poses move to its solution.
void solve_pose_graph(Stage& s, std::vector<PairOutcome> pairs);
/// Step 4: the overlapping registered pairs aligned again from the current poses, then one pose
/// graph over them.
void refine_globally(Stage& s);
/// Step 5: every registered scan's final fitness and RMSE against all the others.
void final_figures(Stage& s);

}  // namespace texgrid::pipeline::multi_scan
