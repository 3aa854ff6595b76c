#pragma once
// Monte Carlo localization, the loop of section V of the textured-occupancy-grid paper: move each
// particle by a motion-model sample, weight it by the sensor model, resample. Weights are kept in
// log space; resampling is low-variance with KLD-adaptive particle counts (Fox 2003) and
// augmented-MCL recovery (random particles when short-term likelihood drops below long-term).
// Every particle's lineage is kept, so the run can report the ancestry of the best particle.
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "localize/core/free_space.hpp"
#include "localize/core/kld.hpp"
#include "localize/core/motion_model.hpp"
#include "localize/core/particle_count.hpp"
#include "localize/core/pose_refine.hpp"
#include "localize/core/sensor_model.hpp"

namespace texgrid::localize {

/// Augmented MCL (Thrun, Burgard, Fox, table 8.3). On by default: a filter that converged to the
/// wrong place recovers instead of staying lost.
struct RecoveryConfig {
  bool enabled = true;
  double alpha_slow = 0.001;  ///< rate of the long-term average likelihood
  double alpha_fast = 0.1;    ///< rate of the short-term average likelihood
};

/// While tracking, widen the motion noise when the fit drops, so the set spreads out to where the
/// robot went instead of only waiting for random particles: each motion sample's deviation from
/// the reported increment is scaled by 1 + (max_scale - 1) * drop, drop = max(0, 1 - w_fast / w_slow)
/// (the recovery signal of Thrun, Burgard, Fox table 8.3; 0 while the fit holds). Off by default:
/// on the degraded CARMEN logs that signal follows how well each building's map fits, not the
/// odometry, and widening lost Orebro at the bad level (docs/experiments.md).
struct MotionWideningConfig {
  bool enabled = false;
  double max_scale = 3.0;  ///< deviation scale at a complete drop (w_fast << w_slow)
  /// The slow average the drop is measured against: the running mean of the fit over the updates
  /// so far (rate max(alpha_slow, 1/n) at the n-th update), not recovery's w_slow, which starts at
  /// the first update's fit and keeps near it for hundreds of updates.
  bool running_mean = false;
};

/// Global localization's first updates, coarse to fine (sensors with
/// SensorModel::refines_global_start): each particle is moved uphill on the observation's
/// likelihood by scan matching before it is weighed (the true pose's basin is narrower than the
/// spacing of uniform draws), and the weights are the likelihood raised to an exponent that rises
/// from first_exponent to 1 over the start (annealing), so that one observation that fits the
/// robot's pose poorly does not remove every hypothesis near it. Recovery's averages see the fit
/// before refinement (refined fits would set a long-term average that tracking never reaches).
struct GlobalStartConfig {
  std::size_t updates = 5;       ///< updates of the start phase; 0: plain uniform start
  double first_exponent = 0.1;   ///< at update k of K: first_exponent^((K + 1 - k) / K)
  PoseRefineConfig refine;
};

struct ParticleFilterConfig {
  ParticleCount particles;  ///< the initial count and KLD-sampling's bounds
  KldConfig kld;
  RecoveryConfig recovery;
  MotionWideningConfig widening;
  GlobalStartConfig global_start;
  double resample_neff_fraction = 1.0;  ///< resample when N_eff < fraction * N (1: every update, as section V)
  bool keep_lineage = true;             ///< store every step's poses and parents (for best_lineage)
  int threads = 0;                      ///< weighting threads; 0: all (TBB default)
};

/// What one update did (results are data).
struct UpdateStats {
  std::size_t particles_weighted = 0;  ///< N at the weighting
  std::size_t particles_after = 0;     ///< N after resampling
  double n_eff = 0.0;                  ///< effective sample size 1 / sum(w^2) at the weighting
  bool resampled = false;
  std::size_t injected = 0;            ///< random particles added by recovery
  double inject_probability = 0.0;
  double motion_scale = 1.0;           ///< widening of the motion noise at this update (1: none)
  bool resampling_delayed = false;     ///< the sensor model asked to skip resampling (BatchWeighing)
  std::size_t zero_weight = 0;         ///< particles the sensor model gave probability zero
  double likelihood_exponent = 1.0;    ///< the weights' exponent on the likelihood (GlobalStartConfig)
  bool refined = false;                ///< the particles were refined by scan matching (GlobalStartConfig)
};

class ParticleFilter {
 public:
  /// One recorded step: the set as weighted, before its resampling.
  struct Step {
    std::vector<formats::Pose2> poses;
    std::vector<std::uint32_t> parents;  ///< index into the previous step, or none (0xFFFFFFFF: drawn, injected)
    std::vector<double> log_w;           ///< normalized log weights at the weighting
  };

  /// `free_space` (optional) is where global initialization and recovery draw random poses.
  ParticleFilter(ParticleFilterConfig config, const FreeSpace* free_space, std::uint64_t seed);

  /// Tracking: n = config.particles.initial_count() particles ~ N(mean, diag(sigma^2)) per axis;
  /// with `candidates_per_particle` k > 1, k * n draws for weigh_start (or the first update) to
  /// weigh and resample to n.
  void init_gaussian(const formats::Pose2& mean, const formats::Pose2& sigma, std::size_t candidates_per_particle = 1);
  /// Weighs the initial set by the observation at the start pose (no motion) and resamples it to
  /// the particle count; step 0 then holds the weighted set, so the estimate and the best lineage
  /// start from a pose the first observation supports rather than from an unweighted draw.
  UpdateStats weigh_start(const SensorModel& sensor, const Observation& z);
  /// Global localization: n particles uniform over the reachable free space (needs free_space);
  /// n = config.particles.max_count() with KLD-sampling, initial_count() without.
  /// With `candidates_per_particle` k > 1 the first set holds k * n draws: the first observation
  /// weighs them all and resampling keeps n (or what KLD-sampling asks for), so the true pose's
  /// neighbourhood is sampled k times denser when it matters most.
  void init_uniform(std::size_t candidates_per_particle = 1);

  /// One iteration of section V for the odometry increment `delta` and the observation z.
  UpdateStats update(const formats::Pose2& delta, const MotionModel& motion, const SensorModel& sensor,
                     const Observation& z);

  // The set as weighted at the last step, before its resampling (what the estimate is made of).
  const std::vector<formats::Pose2>& poses() const { return history_.back().poses; }
  /// Normalized weights (sum 1) of poses().
  std::vector<double> weights() const;
  formats::Pose2 mean() const;
  /// Fraction of the weight within `radius` of `center` (convergence measure).
  double weight_within(const formats::Pose2& center, double radius) const;
  /// The motion-noise scale the next update applies (MotionWideningConfig).
  double motion_scale() const;
  /// Steps recorded: the initial set is step 0, each update adds one.
  std::size_t steps() const { return step_count_; }
  /// The pose, at every step (keep_lineage), of the ancestors of the currently highest-weight particle. Steps
  /// before an ancestor was injected by recovery (it has no parent) are std::nullopt.
  std::vector<std::optional<formats::Pose2>> best_lineage() const;
  /// Every recorded step (keep_lineage), or only the last: the weighted sets a smoother runs back over.
  const std::vector<Step>& history() const { return history_; }

 private:
  static constexpr std::uint32_t kNoParent = 0xFFFFFFFFu;
  struct ResampleResult {
    std::size_t injected = 0;
    double inject_probability = 0.0;
  };
  void weigh(const SensorModel& sensor, const Observation& z, std::vector<double>& log_lik) const;
  /// Steps 1b-2 of update(): weigh poses_, record them (as a new step, or over the last one), resample.
  UpdateStats weigh_and_resample(const SensorModel& sensor, const Observation& z, bool new_step);
  void update_recovery(const std::vector<double>& log_lik, double terms);
  ResampleResult resample();
  void record_step();
  void reset(std::vector<formats::Pose2> poses);

  ParticleFilterConfig config_;
  const FreeSpace* free_space_;
  std::mt19937_64 rng_;
  std::vector<formats::Pose2> poses_;
  std::vector<double> log_w_;             ///< normalized: logsumexp == 0
  std::vector<std::uint32_t> parents_;    ///< of poses_, into the last recorded step
  std::vector<Step> history_;             ///< all steps, or only the last without keep_lineage
  std::size_t step_count_ = 0;
  std::optional<double> log_w_slow_, log_w_fast_;  ///< per-term average likelihoods, log
  std::optional<double> log_w_mean_;               ///< their running mean (MotionWideningConfig::running_mean)
  std::size_t averaged_updates_ = 0;
  std::size_t start_updates_left_ = 0;  ///< of the global start's coarse-to-fine phase
};

/// The weighting step on its own: out[i] = sensor log-likelihood of poses[i], in parallel chunks
/// (TBB; `threads` 0 = all). Deterministic: each pose's value does not depend on the split.
void weigh_particles(const SensorModel& sensor, const Observation& z, std::span<const formats::Pose2> poses,
                     std::span<double> out, int threads = 0);

/// log(sum(exp(v))), stable; -inf for an empty or all -inf v.
double log_sum_exp(const std::vector<double>& v);

}  // namespace texgrid::localize
