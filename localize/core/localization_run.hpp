#pragma once
// A localization run over a robot log: the particle filter fed with each scan's odometry and
// observation, with AMCL-style update gating, and the trajectories the run reports.
#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <vector>

#include "formats/grid2d.hpp"
#include "formats/robot_log.hpp"
#include "formats/trajectory.hpp"
#include "localize/core/motion_noise.hpp"
#include "localize/core/particle_clusters.hpp"
#include "localize/core/particle_filter.hpp"
#include "localize/core/particle_spread.hpp"

namespace texgrid::localize {

using ProgressFn = std::function<void(double)>;

/// What a step reports as the robot's pose.
enum class PoseEstimate {
  heaviest_cluster,  ///< weighted mean of the heaviest particle cluster (ROS amcl; ParticleClusterConfig)
  weighted_mean,     ///< weighted mean of all particles
};

struct LocalizerConfig {
  ParticleFilterConfig filter;  ///< filter.particles: how many particles, at the start and after each update
  PoseEstimate estimate = PoseEstimate::heaviest_cluster;
  ParticleClusterConfig clusters;  ///< bins of the clusters the estimate picks from
  /// Both motion models' noise parameters (make_motion_model builds the chosen one from them).
  MotionNoiseConfig motion;
  /// Kidnapped robot: start uniform over the free space, with KLD's largest set (the initial count
  /// without KLD) times global_candidates draws.
  bool global = false;
  /// Global: uniform draws per particle weighed by the first update; empty: the sensor model's
  /// SensorModel::global_candidates() (40 for the laser models and the camera's).
  std::optional<std::size_t> global_candidates;
  formats::Pose2 initial_sigma{0.2, 0.2, 0.1};  ///< [m, m, rad] tracking: spread of the initial set
  /// Tracking: draws per particle from initial_sigma that the first scan's observation weighs
  /// before the first update, resampled to the particle count; empty: the sensor model's
  /// SensorModel::tracking_candidates() (1, no start weighing, for the laser models).
  std::optional<std::size_t> initial_candidates;
  double update_min_translation = 0.2;     ///< [m] filter updates after this travel (ROS amcl update_min_d)
  double update_min_rotation = 0.5;        ///< [rad] ... or this turn (ROS amcl update_min_a)
  /// Converged (StepRecord::converged), as a user sees it: the particles concentrated around the
  /// estimate (weighted RMS distance to it <= converged_radius, circular heading spread <=
  /// converged_heading) and, when the log has ground truth, the estimate within converged_radius of it.
  double converged_radius = 0.5;           ///< [m]
  double converged_heading = 10.0 * M_PI / 180.0;  ///< [rad]
  double converged_weight = 0.95;          ///< run quality: this much weight near the estimate (run_quality.hpp)
  std::size_t snapshot_count = 4;          ///< particle clouds kept for plots (evenly spaced steps)
  std::size_t max_scans = 0;               ///< use only the first N scans; 0: all
  /// Paths drawn from the smoothing distribution after the run (path_smoother.hpp; needs
  /// filter.keep_lineage): LocalizationResult::smoothed. 0: none.
  std::size_t smoothed_paths = 0;
};

/// One filter update (one step of the reported trajectories).
struct StepRecord {
  double t = 0.0;                ///< [s]
  formats::Pose2 odometry;       ///< the log's odometry at t (dead reckoning)
  formats::Pose2 mean;           ///< the estimate (LocalizerConfig::estimate) after the update
  std::size_t clusters = 0;      ///< particle clusters (ParticleClusterConfig)
  double cluster_weight = 0.0;   ///< share of the weight in the heaviest cluster
  std::array<double, 9> covariance{};  ///< (x, y, yaw) covariance of the particles about `mean`, row-major
  UpdateStats stats;
  double update_ms = 0.0;        ///< wall time of the update
  std::size_t scan_index = 0;    ///< the scan of log.scans this update used (step 0: the first)
  double weight_near_mean = 0.0; ///< fraction of the weight within converged_radius of the mean
  ParticleSpread spread;         ///< around the mean; near: converged_radius and converged_heading
  std::optional<double> weight_near_truth;  ///< ... of the ground truth, when the log has it
  std::optional<double> truth_error;        ///< [m] the estimate's distance to the ground truth, when known
  bool converged = false;                   ///< LocalizerConfig::converged_*
};

struct ParticleSnapshot {
  std::size_t step = 0;
  std::vector<formats::Pose2> poses;
  std::vector<double> weights;
};

struct LocalizationResult {
  std::vector<StepRecord> steps;         ///< step 0 is the initial set (no update)
  formats::Trajectory best;              ///< ancestry of the highest-weight particle at the end
  /// LocalizerConfig::smoothed_paths paths, one pose per step (as steps), from the smoother.
  std::vector<std::vector<formats::Pose2>> smoothed;
  formats::Trajectory mean;              ///< the estimate per step (StepRecord::mean)
  formats::Trajectory dead_reckoning;    ///< odometry, moved into the map frame at the start pose
  std::optional<std::size_t> convergence_step;  ///< first step converged (StepRecord::converged)
  bool stays_converged = false;          ///< converged at every step from convergence_step on
  std::vector<ParticleSnapshot> snapshots;
  std::size_t scans_used = 0, scans_skipped = 0;  ///< scans gated out or without a usable reading
};

/// Nearest pose of a time-sorted trajectory within max_dt of t.
std::optional<formats::Pose2> pose_at(const formats::Trajectory& trajectory, double t, double max_dt);

/// Logs whose scan timestamps do not increase (CSAIL's corrected log prints them with 6 significant
/// digits, so hundreds of scans share one) cannot be associated by time: restamps the scans
/// t0 + i * dt. Returns whether it did.
bool ensure_increasing_timestamps(formats::RobotLog& log, double dt = 0.1);

/// Runs the filter over log.scans (odometry = scan.robot_pose). `initial` is the start pose in
/// the map frame for tracking (ignored with config.global). Throws std::invalid_argument on a
/// log without scans (callers check).
LocalizationResult run_localization(const formats::RobotLog& log, const formats::Grid2D& map,
                                    const MotionModel& motion, const SensorModel& sensor,
                                    const LocalizerConfig& config, const formats::Pose2& initial,
                                    std::uint64_t seed, const ProgressFn& progress = {});

}  // namespace texgrid::localize
