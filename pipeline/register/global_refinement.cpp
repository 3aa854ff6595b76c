// register_scans' steps 4-5: the overlapping pairs aligned again and one pose graph over them (so
// that errors do not accumulate around a loop of stations), then each scan's final figures.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "formats/cloud_ops.hpp"
#include "pipeline/register/gicp.hpp"
#include "pipeline/register/multi_scan_stage.hpp"
#include "pipeline/register/pose_graph.hpp"
#include "pipeline/register/pose_prior.hpp"
#include "pipeline/register/robust_pose_graph.hpp"

namespace texgrid::pipeline::multi_scan {
namespace {

using formats::ColorCloud;
using formats::Pose3;

/// [rad] A pair whose finest-level alignment turns it this far was not where the map put it (the
/// lab's pairs turn <= 0.04 deg; the MRPT Kinect views' up to 7 deg): it is aligned coarse to fine.
constexpr double kFinestPairRad = 0.005;

/// A pair fitting under this fraction of PairConfig::min_fitness at the current poses is not aligned:
/// on the 7-Scenes kitchen no pair starting under half the threshold ended above it.
constexpr double kHopelessFitness = 0.5;
/// That fitness is estimated on every this-many-th point of the figures' sample (a few thousand
/// points: a fraction to about 0.01, where the decision is at 0.1-0.15).
constexpr std::size_t kHopelessSampleStride = 8;

/// The robust pose graph's least kernel scale, in finest voxels (RegistrationConfig::graph_robust_scale_m).
constexpr double kGraphScaleVoxels = 6.0;

}  // namespace

/// The pairs of registered scans the pose graph gets, (i, j) with i < j: each scan with its
/// config.graph_partners most overlapping others (all with graph_partners 0), of those overlapping
/// at least min_overlap. Where every scan sees every other (one room), all pairs would be n² / 2
/// alignments, each costing its source's points whatever the overlap; a scan's best few partners
/// keep every loop closed for a fraction of that, and the rest add the least information.
std::vector<std::pair<std::size_t, std::size_t>> graph_pairs(const Stage& s) {
  std::vector<std::size_t> reg = s.report.order;
  std::sort(reg.begin(), reg.end());
  std::map<std::pair<std::size_t, std::size_t>, double> overlap;
  for (std::size_t a = 0; a < reg.size(); ++a)
    for (std::size_t b = a + 1; b < reg.size(); ++b)
      if (const double o = pair_overlap(s, reg[a], reg[b]); o >= s.config.min_overlap) overlap[{reg[a], reg[b]}] = o;
  const auto limit = s.config.graph_partners > 0 ? static_cast<std::size_t>(s.config.graph_partners) : reg.size();
  std::set<std::pair<std::size_t, std::size_t>> chosen;
  for (const auto k : reg) {
    std::vector<std::pair<double, std::pair<std::size_t, std::size_t>>> partners;  // (-overlap, pair): best first
    for (const auto& [pair, o] : overlap)
      if (pair.first == k || pair.second == k) partners.push_back({-o, pair});
    std::sort(partners.begin(), partners.end());
    for (std::size_t p = 0; p < std::min(partners.size(), limit); ++p) chosen.insert(partners[p].second);
  }
  return {chosen.begin(), chosen.end()};
}

namespace {

/// Step 4's alignment of the pair (i target, j source) from the current poses. The map stage
/// converged every scan at the finest level against scans that include the pair's other, so the
/// pair starts within that level's reach and is aligned there alone, unless that moves it by half
/// the level's voxel or kFinestPairRad (a loosely constrained pair, e.g. a planar scene, whose
/// optimum lies elsewhere): then that alignment stops there and the pair is aligned again from the
/// second coarsest level down. A pair that fits under kHopelessFitness of min_fitness where the
/// map put both scans overlaps too little to pass: it is measured, not aligned.
RegistrationResult realign_pair(const Stage& s, std::size_t i, std::size_t j) {
  const Pose3 guess = s.report.scans[i].T_world_scanner.inverse() * s.report.scans[j].T_world_scanner;
  PairConfig finest = s.config.pair, fine = s.config.pair;
  if (!finest.levels_m.empty()) finest.levels_m = {finest.levels_m[finest_level_index(finest)]};
  if (fine.levels_m.size() > 1) fine.levels_m.erase(fine.levels_m.begin());
  const double voxel_m = finest.levels_m.empty() ? 0.0 : finest.levels_m.front();
  const bool has_fine = fine.levels_m.size() > finest.levels_m.size();
  if (has_fine) {
    finest.stop_beyond_m = 0.5 * voxel_m;
    finest.stop_beyond_rad = kFinestPairRad;
  }
  if (const auto& grid = s.clouds[i].figures; grid && voxel_m > 0.0) {
    const double inlier_m = finest.inlier_factor * voxel_m;
    const auto& source = s.clouds[j].cloud;
    const auto m = detail::measure_pair(*grid, source, guess, inlier_m, 2.0 * inlier_m,
                                        kHopelessSampleStride * source_stride(source.size(), finest));
    if (m.fitness < kHopelessFitness * finest.min_fitness) {
      RegistrationResult r;
      r.T_target_source = guess;
      r.fitness = m.fitness;
      r.rmse_m = m.rmse_m;
      r.overlap = m.overlap;
      r.inliers = m.inliers;
      r.failure = fmt::format("fitness {:.3f} at the current poses, under {} of the threshold {:.3f}: not aligned",
                              m.fitness, kHopelessFitness, finest.min_fitness);
      return r;
    }
  }
  RegistrationResult r = align_prepared(s.clouds[i], s.clouds[j], guess, finest);
  const Pose3 moved = guess.inverse() * r.T_target_source;
  const double moved_m = moved.translation().norm(), moved_rad = Eigen::AngleAxisd(moved.linear()).angle();
  spdlog::debug("pair {} -> {} at the finest level: moved {:.4f} m / {:.3f} deg in {} iterations{}", s.inputs[j].id,
                s.inputs[i].id, moved_m, moved_rad * 180.0 / M_PI, r.iterations, r.ok() ? "" : ": " + r.failure);
  const bool stayed_near = moved_m < 0.5 * voxel_m && moved_rad < kFinestPairRad;
  if (has_fine && (!r.ok() || !stayed_near)) r = align_prepared(s.clouds[i], s.clouds[j], guess, fine);
  return r;
}

/// [m] The lever arm at which a rotation disagreement counts as a shift: the scans' RMS range
/// from their own origins (their finest level).
double scene_length_m(const Stage& s) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto k : s.report.order) {
    const auto& levels = s.clouds[k].levels;
    if (levels.empty()) continue;
    const auto& points = levels[finest_level_index(s.config.pair)]->points;
    for (std::size_t i = 0; i < points.size(); i += 16, ++n) sum += points[i].cast<double>().squaredNorm();
  }
  return n > 0 ? std::max(std::sqrt(sum / static_cast<double>(n)), 0.1) : 1.0;
}

/// The prior factors of the scans whose input states an uncertainty (RegistrationConfig::pose_priors):
/// each held at its initial pose by a fixed node at the identity, appended to `poses` / `fixed`.
std::vector<PoseGraphEdge> prior_edges(const Stage& s, const std::vector<PoseGraphEdge>& edges,
                                       std::vector<Pose3>& poses, std::vector<bool>& fixed) {
  std::vector<PoseGraphEdge> priors;
  if (!s.config.pose_priors) return priors;
  std::vector<PairScale> scales;
  for (const auto& p : s.report.pairs)
    if (p.used_in_graph) scales.push_back({p.result.information, p.result.rmse_m, p.result.inliers});
  const auto& levels = s.config.pair.levels_m;
  const double voxel_m = levels.empty() ? s.config.map_voxel_m : levels[finest_level_index(s.config.pair)];
  const double metric = metric_per_edge_unit(scales, 0.1 * voxel_m);
  if (metric <= 0.0 || edges.empty()) return priors;
  const std::size_t holder = poses.size();
  for (std::size_t k = 0; k < s.inputs.size(); ++k) {
    const auto& in = s.inputs[k];
    if (fixed[k] || (in.sigma_m <= 0.0 && in.sigma_rad <= 0.0)) continue;
    priors.push_back(prior_edge(holder, k, in.T_world_scanner, in.sigma_m > 0.0 ? in.sigma_m : s.config.default_sigma_m,
                                in.sigma_rad > 0.0 ? in.sigma_rad : s.config.default_sigma_rad, metric));
  }
  if (!priors.empty()) {
    poses.push_back(Pose3::Identity());
    fixed.push_back(true);
  }
  return priors;
}

}  // namespace

PairOutcome align_graph_pair(const Stage& s, std::size_t i, std::size_t j) {
  const auto pair_start = std::chrono::steady_clock::now();
  PairOutcome pair{j, i, realign_pair(s, i, j), false};
  spdlog::debug("pair {} -> {}: {} iterations, fitness {:.3f}, overlap {:.3f}, {:.2f} s", s.inputs[j].id,
                s.inputs[i].id, pair.result.iterations, pair.result.fitness, pair.result.overlap, seconds_since(pair_start));
  return pair;
}

/// Step 4: the overlapping registered pairs (graph_pairs) aligned again, then one pose graph over them.
void refine_globally(Stage& s) {
  const auto candidates = graph_pairs(s);
  std::vector<PairOutcome> pairs(candidates.size());
  tbb::parallel_for(std::size_t{0}, candidates.size(),
                    [&](std::size_t k) { pairs[k] = align_graph_pair(s, candidates[k].first, candidates[k].second); });
  solve_pose_graph(s, std::move(pairs));
}

void solve_pose_graph(Stage& s, std::vector<PairOutcome> pairs) {
  std::vector<PoseGraphEdge> edges;
  std::vector<std::size_t> edge_pair;  // index into pairs of each edge
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    auto& p = pairs[k];
    if (!p.result.ok()) continue;
    p.used_in_graph = true;
    edges.push_back({p.target, p.source, p.result.T_target_source, p.result.information});
    edge_pair.push_back(k);
  }
  std::vector<Pose3> poses;
  std::vector<bool> fixed;
  const std::size_t anchor = s.report.order.front();
  const auto& anchor_in = s.inputs[anchor];
  const bool by_priors = s.config.anchor_by_priors && s.config.pose_priors && (anchor_in.sigma_m > 0.0 || anchor_in.sigma_rad > 0.0);
  for (std::size_t k = 0; k < s.inputs.size(); ++k) {
    poses.push_back(s.report.scans[k].T_world_scanner);
    // A refused scan keeps its initial pose: the pairs that would drag it are what was refused.
    fixed.push_back(!s.report.scans[k].registered || (k == anchor && !by_priors) || s.report.scans[k].refused);
  }
  const double length_m = scene_length_m(s);
  for (std::size_t e = 0; e < edges.size(); ++e)
    pairs[edge_pair[e]].disagreement_m = edge_disagreement_m(edges[e], poses, length_m);
  s.report.pairs = std::move(pairs);
  if (edges.empty() || !s.config.global_refinement) return;
  const std::vector<PoseGraphEdge> priors = prior_edges(s, edges, poses, fixed);
  if (by_priors && priors.empty()) fixed[anchor] = true;  // nothing else holds the frame
  RobustGraphConfig robust;
  const auto& levels = s.config.pair.levels_m;
  robust.scale_m = s.config.graph_robust_scale_m > 0.0
                       ? s.config.graph_robust_scale_m
                       : kGraphScaleVoxels * (levels.empty() ? s.config.map_voxel_m : levels[finest_level_index(s.config.pair)]);
  robust.length_m = length_m;
  if (s.config.graph_robust_scale_m < 0.0) robust.rounds = 0;
  std::vector<PoseGraphEdge> all = edges;
  all.insert(all.end(), priors.begin(), priors.end());
  const auto result = robust.rounds > 0
                          ? optimize_robust_pose_graph(poses, edges, fixed, s.config.graph_iterations, robust, priors)
                          : RobustGraphResult{optimize_pose_graph(poses, all, fixed, s.config.graph_iterations), 0.0,
                                              std::vector<double>(edges.size(), 1.0), {}};
  const auto& graph = result.graph;
  std::size_t down = 0;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    auto& p = s.report.pairs[edge_pair[e]];
    p.weight = result.weights[e];
    p.disagreement_m = edge_disagreement_m(edges[e], graph.poses, length_m);
    if (p.weight < robust.reported_weight) {
      ++down;
      spdlog::warn("pose graph: pair {} -> {} disagrees with the rest by {:.3f} m: down-weighted to {:.2f}",
                   s.inputs[p.source].id, s.inputs[p.target].id, p.disagreement_m, p.weight);
    }
  }
  spdlog::info("pose graph: {} edges ({} down-weighted, kernel scale {:.3f} m), {} pose priors, cost {:.4g} -> {:.4g} in {} iterations",
               edges.size(), down, result.scale_m, priors.size(), graph.initial_cost, graph.final_cost, graph.iterations);
  for (std::size_t k = 0; k < s.report.scans.size(); ++k) s.report.scans[k].T_world_scanner = graph.poses[k];
}

/// Step 5: each registered scan against all the others at the final poses, in one grid of every
/// scan's finest level (or, poses given, its cloud thinned to the map's voxel) in the world frame;
/// a scan's queries exclude its own points.
void final_figures(Stage& s) {
  const double inlier_m = s.config.pair.inlier_factor * s.config.map_voxel_m;
  std::vector<Eigen::Vector3f> world;
  std::vector<detail::IndexRange> own(s.inputs.size());
  for (const auto k : s.report.order) {
    const Eigen::Isometry3f T = s.report.scans[k].T_world_scanner.cast<float>();
    const auto& levels = s.clouds[k].levels;
    const ColorCloud thinned =
        levels.empty() ? formats::voxel_downsample(s.clouds[k].cloud, s.config.map_voxel_m) : ColorCloud{};
    const auto& points = levels.empty() ? thinned.points : levels[finest_level_index(s.config.pair)]->points;
    own[k].begin = static_cast<std::uint32_t>(world.size());
    for (const auto& p : points) world.push_back(T * p);
    own[k].end = static_cast<std::uint32_t>(world.size());
  }
  if (s.report.order.size() < 2) return;  // nothing to measure against
  const detail::NeighborGrid grid(world, inlier_m);
  tbb::parallel_for(std::size_t{0}, s.report.order.size(), [&](std::size_t o) {
    const auto k = s.report.order[o];
    auto& out = s.report.scans[k];
    const auto& cloud = s.clouds[k].cloud;
    const auto m = detail::measure_pair(grid, cloud, out.T_world_scanner, inlier_m, inlier_m,
                                        source_stride(cloud.size(), s.config.pair), own[k]);
    out.final_fitness = m.fitness;
    out.final_rmse_m = m.rmse_m;
  });
}

}  // namespace texgrid::pipeline::multi_scan
