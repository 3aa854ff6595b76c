// register_scans: preprocess, order by overlap, align to the growing map (steps 1-3), then the
// pose graph and the final figures (global_refinement.cpp).
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <ctime>

#include "formats/cloud_ops.hpp"
#include "pipeline/register/cloud_metrics.hpp"
#include "pipeline/register/gicp.hpp"
#include "pipeline/register/multi_scan_stage.hpp"
#include "pipeline/register/registration.hpp"
#include "pipeline/register/trust_region.hpp"

namespace texgrid::pipeline {
namespace multi_scan {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double pair_overlap(const Stage& s, std::size_t i, std::size_t j) {
  const formats::Pose3 T_i_j = s.report.scans[i].T_world_scanner.inverse() * s.report.scans[j].T_world_scanner;
  const double r = s.config.overlap_radius_m;
  const auto directed = [&](std::size_t target, std::size_t source, const formats::Pose3& T_target_source) {
    return detail::measure_pair(*s.coarse_grids[target], s.coarse[source], T_target_source, r, r).overlap;
  };
  return std::max(directed(i, j, T_i_j), directed(j, i, T_i_j.inverse()));
}

}  // namespace multi_scan

namespace {

using namespace multi_scan;

using formats::ColorCloud;
using formats::Pose3;

constexpr double kOverlapVoxelM = 0.2;  ///< [m] clouds are thinned to this for overlap estimates
/// A scan fitting the map this well (fraction of its points within the inlier distance) from its
/// first guess is in the right basin: the second guess could only fit a few points better.
constexpr double kConvincingFitness = 0.95;
/// [rad] Two poses of a scan this close in rotation (and within the next level's voxel) share a basin.
constexpr double kSameBasinRad = 0.02;

/// Merged world-frame cloud of the registered scans in `members`, voxel-thinned.
ColorCloud merged_map(const Stage& s, const std::vector<std::size_t>& members) {
  ColorCloud map;
  for (const auto k : members) {
    const ColorCloud w = formats::transformed(s.clouds[k].cloud, s.report.scans[k].T_world_scanner);
    map.points.insert(map.points.end(), w.points.begin(), w.points.end());
  }
  return formats::voxel_downsample(map, s.config.map_voxel_m);
}

/// Scan k, registered, merged into every level of the growing map.
void add_to_map(Stage& s, std::size_t k) {
  s.map.resize(s.config.pair.levels_m.size());
  for (std::size_t l = 0; l < s.map.size(); ++l) s.map[l].add(*s.clouds[k].levels[l], s.report.scans[k].T_world_scanner);
}

/// The growing map (the scans in s.report.order), prepared: every level merged from the members'
/// own levels (their covariances and sensor-facing normals moved into the world, nothing estimated
/// again); the finest merged level doubles as the cloud the figures are measured on.
PreparedCloud prepared_map(const Stage& s) {
  PreparedCloud map;
  if (s.config.pair.levels_m.empty()) {
    map.cloud = merged_map(s, s.report.order);
    return map;
  }
  for (std::size_t l = 0; l < s.map.size(); ++l)
    map.levels.push_back(std::make_shared<const detail::LevelCloud>(
        s.map[l].cloud(s.config.pair.correspondence_factor * s.config.pair.levels_m[l])));
  map.cloud.points = map.levels[finest_level_index(s.config.pair)]->points;
  map.figures = figures_grid(map.cloud, s.config.pair);
  return map;
}


Status fail_scan(Stage& s, std::size_t k, const std::string& why) {
  auto& out = s.report.scans[k];
  out.registered = false;
  out.failure = why;
  if (!s.config.allow_partial) return StageFailed(fmt::format("scan {}: {}", out.id, why));
  spdlog::warn("scan {}: {}; left out (--allow-partial)", out.id, why);
  return {};
}

/// Whether two poses of one scan lie within shift_m and turn_rad of each other.
bool near(const Pose3& a, const Pose3& b, double shift_m, double turn_rad) {
  const Pose3 d = a.inverse() * b;
  return d.translation().norm() < shift_m && Eigen::AngleAxisd(d.linear()).angle() < turn_rad;
}

/// Step 3 for one scan, from two guesses: the parent's correction carried over to it (right when the
/// initial errors are shared, e.g. drift) and its own initial pose (right when they are independent,
/// e.g. hand placement; carrying a parent's error over doubles it). The better fit wins; a first
/// fit of kConvincingFitness or more leaves the second nothing to win, and it is not tried. Nor is
/// it when the second guess's coarse level lands next to the first fit (within the next level's
/// voxel): the finer levels would only take it back to the fit they already converged to.
RegistrationResult align_to_map(const Stage& s, const PreparedCloud& map, std::size_t k, const Pose3& carried) {
  const Pose3& own = s.inputs[k].T_world_scanner;
  RegistrationResult best = align_prepared(map, s.clouds[k], carried, s.config.pair);
  if (best.ok() && best.fitness >= kConvincingFitness) return best;
  if (near(carried, own, 0.02, 0.01)) return best;  // one guess, really
  const auto& levels = s.config.pair.levels_m;
  if (best.ok() && levels.size() > 1 &&
      near(align_coarse(map, s.clouds[k], own, s.config.pair), best.T_target_source, levels[1], kSameBasinRad))
    return best;
  RegistrationResult other = align_prepared(map, s.clouds[k], own, s.config.pair);
  if (other.ok() && (!best.ok() || other.fitness > best.fitness)) best = std::move(other);
  return best;
}

}  // namespace

namespace multi_scan {

/// Steps 2-3: maximum spanning tree on overlap (Prim), each new scan aligned to the growing map.
Status grow_map(Stage& s, const std::vector<Pose3>& initial, const formats::ProgressFn& progress) {
  const std::size_t n = s.inputs.size();
  std::vector<std::vector<double>> overlap(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (s.report.scans[i].failure.empty() && s.report.scans[j].failure.empty())
        overlap[i][j] = overlap[j][i] = pair_overlap(s, i, j);
  std::vector<bool> done(n, false);
  for (std::size_t k = 0; k < n; ++k) done[k] = !s.report.scans[k].failure.empty();
  std::vector<std::size_t>& order = s.report.order;
  const auto anchor = static_cast<std::size_t>(std::find(done.begin(), done.end(), false) - done.begin());
  if (anchor == n) return StageFailed("no usable scan to register");
  order.push_back(anchor);
  done[anchor] = true;
  s.report.scans[anchor].registered = true;
  s.report.scans[anchor].to_map.converged = true;
  add_to_map(s, anchor);
  while (true) {
    double best = -1.0;
    std::size_t parent = 0, next = n;
    for (const auto t : order)
      for (std::size_t c = 0; c < n; ++c)
        if (!done[c] && overlap[t][c] > best) best = overlap[t][c], parent = t, next = c;
    if (next == n) break;
    done[next] = true;
    if (best < s.config.min_overlap) {
      const auto why = fmt::format("no overlap with the registered scans at the initial pose (best {:.3f} < {:.3f})",
                                   best, s.config.min_overlap);
      if (auto st = fail_scan(s, next, why); !st) return st;
      continue;
    }
    auto& out = s.report.scans[next];
    const auto map_start = std::chrono::steady_clock::now();
    const PreparedCloud map = prepared_map(s);
    const double map_s = seconds_since(map_start);
    out.to_map = align_to_map(s, map, next,
                              s.report.scans[parent].T_world_scanner * initial[parent].inverse() * initial[next]);
    spdlog::debug("scan {}: map of {} points made in {:.2f} s, aligned in {:.2f} s", out.id, map.cloud.size(), map_s,
                  seconds_since(map_start) - map_s);
    spdlog::info("scan {} -> map ({} scans): fitness {:.3f}, rmse {:.4f} m, {} iterations{}", out.id, order.size(),
                 out.to_map.fitness, out.to_map.rmse_m, out.to_map.iterations,
                 out.to_map.ok() ? "" : ", FAILED: " + out.to_map.failure);
    if (!out.to_map.ok()) {
      if (auto st = fail_scan(s, next, "alignment to the map failed: " + out.to_map.failure); !st) return st;
      continue;
    }
    out.T_world_scanner = out.to_map.T_target_source;
    apply_trust_region(s, map, next, out);
    out.registered = true;
    order.push_back(next);
    add_to_map(s, next);
    if (progress) progress(0.2 + 0.5 * static_cast<double>(order.size()) / static_cast<double>(n));
  }
  return {};
}

Status prepare_stage(Stage& s, std::vector<Pose3>& initial, const std::vector<bool>& needed) {
  const auto& scans = s.inputs;
  const auto& config = s.config;
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  const auto wanted = [&](std::size_t k) { return needed.empty() || needed[k]; };
  s.clouds.assign(scans.size(), PreparedCloud{});
  s.coarse.assign(scans.size(), ColorCloud{});
  s.report.method = config.pair.method;
  PreprocessConfig preprocess = config.preprocess;
  preprocess.normal_neighbors = 0;  // every level gets its own normals and covariances (prepare_cloud)
  std::vector<Result<ColorCloud>> pre(scans.size(), Result<ColorCloud>(ColorCloud{}));
  // Preprocessing apart from the levels, so that the report can say what the alignment took.
  tbb::parallel_for(std::size_t{0}, scans.size(), [&](std::size_t k) {
    if (wanted(k)) pre[k] = preprocess_scan(scans[k].cloud, preprocess, scans[k].id);
  });
  s.report.preprocess_seconds = seconds_since(start);
  s.report.preprocess_cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  if (config.refine)
    tbb::parallel_for(std::size_t{0}, scans.size(), [&](std::size_t k) {
      if (wanted(k) && pre[k]) s.clouds[k] = prepare_cloud(*pre[k], config.pair);
    });
  spdlog::debug("registration: scans preprocessed in {:.2f} s, their levels prepared in {:.2f} s",
                s.report.preprocess_seconds, seconds_since(start) - s.report.preprocess_seconds);
  s.coarse_grids.resize(scans.size());
  for (std::size_t k = 0; k < scans.size(); ++k) {
    s.report.scans.push_back({scans[k].id, scans[k].T_world_scanner, false, {}, {}, 0.0, 0.0, 0.0, 0.0, 0.0, false, false, {}});
    initial.push_back(scans[k].T_world_scanner);
    if (!wanted(k)) continue;
    if (!pre[k]) {
      if (auto st = fail_scan(s, k, pre[k].error().message); !st) return st;
      continue;
    }
    if (!config.refine) s.clouds[k].cloud = std::move(pre[k]).value();
    s.coarse[k] = formats::voxel_downsample(s.clouds[k].cloud, kOverlapVoxelM);
    s.coarse_grids[k] = std::make_shared<const detail::NeighborGrid>(s.coarse[k].points, config.overlap_radius_m);
  }
  return {};
}

}  // namespace multi_scan

Result<RegistrationReport> register_scans(const std::vector<ScanInput>& scans, const RegistrationConfig& config,
                                          const formats::ProgressFn& progress) {
  if (scans.empty()) return StageFailed("no scans to register");
  const auto start = std::chrono::steady_clock::now();
  const auto seconds = [&start] { return seconds_since(start); };
  Stage s{scans, config, {}, {}, {}};
  std::vector<Pose3> initial;
  if (auto st = prepare_stage(s, initial); !st) return st.error();
  if (progress) progress(0.2);
  const double prepared_s = seconds();
  if (config.refine) {
    if (auto st = grow_map(s, initial, progress); !st) return st.error();
  } else {
    for (std::size_t k = 0; k < scans.size(); ++k)
      if (s.report.scans[k].failure.empty()) {
        s.report.scans[k].registered = true;
        s.report.scans[k].to_map.converged = true;  // poses given (e.g. by targets), trusted as they are
        s.report.order.push_back(k);
      }
    if (s.report.order.empty()) return StageFailed("no usable scan to register");
  }
  if (progress) progress(0.7);
  const double grown_s = seconds();
  if (config.refine) refine_globally(s);
  const double refined_s = seconds();
  final_figures(s);
  judge_scans(s);
  spdlog::info("registration: preprocessing and levels {:.2f} s, map {:.2f} s, pairs + pose graph {:.2f} s, figures {:.2f} s",
               prepared_s, grown_s - prepared_s, refined_s - grown_s, seconds() - refined_s);
  if (progress) progress(1.0);
  return s.report;
}

formats::RegistrationBlock to_registration_block(const RegistrationReport& report) {
  formats::RegistrationBlock block;
  block.method = std::string(registration_method_name(report.method));
  for (const auto& scan : report.scans) {
    if (!scan.registered) continue;
    formats::ScanRegistration r{scan.id, scan.final_fitness, scan.final_rmse_m, scan.to_map.iterations,
                                scan.to_map.converged};
    r.moved_m = scan.moved_m;
    r.moved_deg = scan.moved_rad * 180.0 / M_PI;
    r.move_sigmas = scan.move_sigmas;
    r.degenerate_directions = scan.to_map.degenerate_directions;
    r.degenerate = scan.to_map.degenerate;
    r.smallest_eigenvalue = scan.to_map.smallest_eigenvalue;
    r.eigenvalue_ratio = scan.to_map.eigenvalue_ratio;
    r.suspect = scan.suspect;
    r.suspect_reason = scan.suspect_reason;
    block.scans.push_back(std::move(r));
  }
  for (const auto& p : report.pairs) {
    const auto& r = p.result;
    formats::PairRegistration pair{report.scans[p.source].id, report.scans[p.target].id, r.fitness, r.rmse_m, r.overlap,
                                   r.iterations, r.converged && r.ok()};
    pair.disagreement_m = p.disagreement_m;
    pair.weight = p.weight;
    pair.degenerate_directions = r.degenerate_directions;
    pair.eigenvalue_ratio = r.eigenvalue_ratio;
    block.pairs.push_back(std::move(pair));
  }
  return block;
}

}  // namespace texgrid::pipeline
