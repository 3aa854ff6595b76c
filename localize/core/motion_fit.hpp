#pragma once
// Maximum-likelihood fit of a motion model's noise terms to odometry increments against reference
// increments (ground truth, corrected poses or a laser run's trajectory). Each model splits the
// reference-minus-odometry difference into independent Gaussian terms whose variance is linear in
// known regressors (Eliazar & Parr, ICML 2004, section 3; Thrun et al., Probabilistic Robotics
// table 5.6); each term is fitted by expectation-maximization over its variance components.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "formats/pose.hpp"
#include "formats/status.hpp"
#include "localize/core/motion_noise.hpp"

namespace texgrid::localize {

/// One step: the odometry increment and the reference increment over the same interval, each the
/// later pose expressed in the earlier one (formats::between).
struct MotionSample {
  formats::Pose2 odometry;
  formats::Pose2 reference;
};

struct MotionFitConfig {
  /// The spreads as functions of the reference increment: the likelihood of the odometry given the
  /// true motion (how sim::MotionNoise draws it). Off: functions of the odometry increment, the
  /// likelihood of the true motion given the odometry that the filter samples from. The two differ
  /// where the noise is a sizeable part of the motion (a turn T' = T + noise reports noise as turning).
  bool spreads_from_reference = false;
  double min_translation_m = 1e-3;  ///< steps whose given increment moves less than this ...
  double min_rotation_rad = 1e-3;   ///< ... and turns less than this carry no noise in the models: skipped
  /// Eliazar-Parr: fit the mean terms mu_* as well. Off by default: where the true motion has no
  /// variation of its own (straight legs: the true turn is 0), the mean given the odometry absorbs
  /// the odometry's noise (mu_tt -> -1), which does not carry over to a log that turns more.
  bool fit_bias = false;
  int max_iterations = 5000;        ///< EM iterations per term at most
  double tolerance = 1e-10;         ///< stop when the log-likelihood gains less than this per sample
  std::size_t min_samples = 10;     ///< fewer usable steps: kBadInput
};

/// One noise term's residuals under the fitted model: (residual - mean) / std per step.
struct TermResiduals {
  std::string name;                  ///< "along", "across", "turn" | "rotation", "translation"
  std::vector<double> standardized;  ///< ~ N(0, 1) where the model fits
};

struct MotionFit {
  std::string model;
  MotionNoiseConfig config;                               ///< the start config with the fitted terms set
  std::vector<std::pair<std::string, double>> parameters;  ///< the fitted parameters, by name
  double log_likelihood = 0.0;        ///< of the residuals in the model's noise coordinates, fitted
  double start_log_likelihood = 0.0;  ///< the same under the start config
  std::size_t samples_used = 0, samples_skipped = 0;
  int iterations = 0;                 ///< the most EM iterations any term took
  std::vector<TermResiduals> residuals;
};

/// Increments of consecutive pose pairs: odometry[i] vs odometry[i-1] and reference[i] vs
/// reference[i-1]. The two vectors must be the same length (else empty).
std::vector<MotionSample> motion_samples(std::span<const formats::Pose2> odometry,
                                         std::span<const formats::Pose2> reference);

/// Fits model ("eliazar-parr" | "odometry"); kUsage for an unknown model, kBadInput when fewer than
/// config.min_samples steps are usable or a term has no step that informs it.
Result<MotionFit> fit_motion_model(std::string_view model, std::span<const MotionSample> samples,
                                   const MotionNoiseConfig& start = {}, const MotionFitConfig& config = {});

/// Log-likelihood of the samples under `noise` (same coordinates and skipping as the fit).
Result<double> motion_log_likelihood(std::string_view model, std::span<const MotionSample> samples,
                                     const MotionNoiseConfig& noise, const MotionFitConfig& config = {});

/// The samples' standardized residuals per term under `noise` (same coordinates and skipping as the fit).
Result<std::vector<TermResiduals>> motion_residuals(std::string_view model, std::span<const MotionSample> samples,
                                                    const MotionNoiseConfig& noise, const MotionFitConfig& config = {});

}  // namespace texgrid::localize
