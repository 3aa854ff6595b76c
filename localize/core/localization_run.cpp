#include "localize/core/localization_run.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "localize/core/path_smoother.hpp"

namespace texgrid::localize {

std::optional<formats::Pose2> pose_at(const formats::Trajectory& trajectory, double t, double max_dt) {
  if (trajectory.empty()) return std::nullopt;
  auto it = std::lower_bound(trajectory.begin(), trajectory.end(), t,
                             [](const formats::StampedPose& p, double v) { return p.t < v; });
  const formats::StampedPose* best = nullptr;
  if (it != trajectory.end()) best = &*it;
  if (it != trajectory.begin() && (best == nullptr || t - std::prev(it)->t < best->t - t)) best = &*std::prev(it);
  if (std::abs(best->t - t) > max_dt) return std::nullopt;
  return formats::to_pose2(best->pose);
}

bool ensure_increasing_timestamps(formats::RobotLog& log, double dt) {
  bool increasing = true;
  for (std::size_t i = 1; i < log.scans.size() && increasing; ++i) increasing = log.scans[i].t > log.scans[i - 1].t;
  if (increasing) return false;
  const double t0 = log.scans.empty() ? 0.0 : log.scans.front().t;
  for (std::size_t i = 0; i < log.scans.size(); ++i) log.scans[i].t = t0 + dt * double(i);
  return true;
}

namespace {

formats::StampedPose stamped(double t, const formats::Pose2& p) { return {t, formats::to_pose3(p)}; }

bool moved_enough(const formats::Pose2& delta, const LocalizerConfig& config) {
  return std::hypot(delta.x, delta.y) >= config.update_min_translation ||
         std::abs(delta.yaw) >= config.update_min_rotation;
}

/// Steps at which particle clouds are kept: the first updates matter most in a global run.
std::vector<std::size_t> snapshot_steps(std::size_t expected_steps, std::size_t count) {
  std::vector<std::size_t> steps;
  for (std::size_t k = 0; k < count; ++k) {
    steps.push_back(count <= 1 ? 0 : (k * k * expected_steps) / ((count - 1) * (count - 1)));
  }
  return steps;
}

/// Weighted (x, y, yaw) covariance of the particles about `mean`, yaw deviations wrapped.
std::array<double, 9> particle_covariance(const ParticleFilter& filter, const formats::Pose2& mean) {
  std::array<double, 9> c{};
  const auto& poses = filter.poses();
  const auto weights = filter.weights();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double d[3] = {poses[i].x - mean.x, poses[i].y - mean.y, formats::wrap_angle(poses[i].yaw - mean.yaw)};
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) c[static_cast<std::size_t>(r * 3 + k)] += weights[i] * d[r] * d[k];
  }
  return c;
}

void record(LocalizationResult& result, const ParticleFilter& filter, const LocalizerConfig& config,
            const formats::RobotLog& log, StepRecord step, const std::vector<std::size_t>& snapshots) {
  const auto clusters = particle_clusters(filter.poses(), filter.weights(), config.clusters);
  step.clusters = clusters.size();
  step.cluster_weight = clusters.empty() ? 0.0 : clusters.front().weight;
  step.mean = config.estimate == PoseEstimate::heaviest_cluster && !clusters.empty() ? clusters.front().mean
                                                                                     : filter.mean();
  step.covariance = particle_covariance(filter, step.mean);
  step.weight_near_mean = filter.weight_within(step.mean, config.converged_radius);
  step.spread = particle_spread(filter.poses(), filter.weights(), step.mean, config.converged_radius,
                                config.converged_heading);
  if (const auto truth = pose_at(log.groundtruth, step.t, 0.05)) {
    step.weight_near_truth = filter.weight_within(*truth, config.converged_radius);
    step.truth_error = std::hypot(step.mean.x - truth->x, step.mean.y - truth->y);
  }
  step.converged = step.spread.xy <= config.converged_radius && step.spread.yaw <= config.converged_heading &&
                   step.truth_error.value_or(0.0) <= config.converged_radius;
  const std::size_t index = result.steps.size();
  if (std::find(snapshots.begin(), snapshots.end(), index) != snapshots.end()) {
    result.snapshots.push_back({index, filter.poses(), filter.weights()});
  }
  result.mean.push_back(stamped(step.t, step.mean));
  result.steps.push_back(step);
}

void finish(LocalizationResult& result, const ParticleFilter& filter, const MotionModel& motion,
            const LocalizerConfig& config, std::uint64_t seed) {
  if (config.smoothed_paths > 0 && filter.history().size() == result.steps.size()) {
    std::vector<formats::Pose2> deltas(result.steps.size());
    for (std::size_t k = 1; k < deltas.size(); ++k)
      deltas[k] = formats::between(result.steps[k].odometry, result.steps[k - 1].odometry);
    result.smoothed = sample_smoothed_paths(filter.history(), deltas, motion, config.smoothed_paths,
                                            seed ^ 0x5DEECE66Dull);
  }
  const auto lineage = filter.best_lineage();
  for (std::size_t k = 0; k < result.steps.size(); ++k) {
    // Steps before the best particle's ancestor was injected by recovery have no ancestry.
    const auto& p = k < lineage.size() && lineage[k] ? *lineage[k] : result.steps[k].mean;
    result.best.push_back(stamped(result.steps[k].t, p));
  }
  for (std::size_t k = 0; k < result.steps.size(); ++k) {
    if (result.steps[k].converged) {
      if (!result.convergence_step) result.convergence_step = k, result.stays_converged = true;
    } else if (result.convergence_step) {
      result.stays_converged = false;
    }
  }
}

}  // namespace

LocalizationResult run_localization(const formats::RobotLog& log, const formats::Grid2D& map,
                                    const MotionModel& motion, const SensorModel& sensor,
                                    const LocalizerConfig& config, const formats::Pose2& initial,
                                    std::uint64_t seed, const ProgressFn& progress) {
  if (log.scans.empty()) throw std::invalid_argument("run_localization: the log has no scans");
  const std::size_t n_scans = config.max_scans > 0 ? std::min(config.max_scans, log.scans.size()) : log.scans.size();
  std::unique_ptr<FreeSpace> free_space;
  if (count_free_cells(map) > 0) free_space = std::make_unique<FreeSpace>(map);
  if (config.global && !free_space) throw std::invalid_argument("run_localization: global mode on a map without free cells");
  ParticleFilter filter(config.filter, free_space.get(), seed);
  if (config.global) filter.init_uniform(config.global_candidates.value_or(sensor.global_candidates()));
  LocalizationResult result;
  const auto snapshots = snapshot_steps(std::max<std::size_t>(1, n_scans / 4), config.snapshot_count);
  const auto& first = log.scans.front();
  const formats::Pose2 odom_to_map = formats::compose(initial, formats::between({}, first.robot_pose));
  StepRecord step0;
  step0.t = first.t, step0.odometry = first.robot_pose;
  if (!config.global) {
    const std::size_t candidates = config.initial_candidates.value_or(sensor.tracking_candidates());
    filter.init_gaussian(initial, config.initial_sigma, candidates);
    const Observation z0{first.t, &first, nullptr, &log};
    if (candidates > 1 && sensor.accepts(z0)) step0.stats = filter.weigh_start(sensor, z0);
  }
  record(result, filter, config, log, step0, snapshots);
  formats::Pose2 last_odom = first.robot_pose;
  for (std::size_t i = 0; i < n_scans; ++i) {
    const auto& scan = log.scans[i];
    result.dead_reckoning.push_back(stamped(scan.t, formats::compose(odom_to_map, scan.robot_pose)));
    const auto delta = formats::between(scan.robot_pose, last_odom);
    const Observation z{scan.t, &scan, nullptr, &log};
    if (i == 0 || !moved_enough(delta, config) || !sensor.accepts(z)) {
      if (i > 0) ++result.scans_skipped;
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    StepRecord step;
    step.stats = filter.update(delta, motion, sensor, z);
    step.update_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    step.t = scan.t, step.odometry = scan.robot_pose, step.scan_index = i;
    last_odom = scan.robot_pose;
    ++result.scans_used;
    record(result, filter, config, log, step, snapshots);
    if (progress) progress(double(i + 1) / double(n_scans));
  }
  finish(result, filter, motion, config, seed);
  return result;
}

}  // namespace texgrid::localize
