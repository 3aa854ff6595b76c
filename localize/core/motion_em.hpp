#pragma once
// A motion model learned without reference poses: the expectation-maximization of Eliazar & Parr,
// "Learning probabilistic motion models for mobile robots" (ICML 2004, section 4): localize with
// the current model (E-step: the filter's trajectory stands in for the unknown true path), fit the
// model's noise terms to the odometry against that trajectory (M-step: motion_fit), repeat until
// the parameters settle.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "formats/grid2d.hpp"
#include "formats/robot_log.hpp"
#include "formats/status.hpp"
#include "localize/core/localization_run.hpp"
#include "localize/core/motion_fit.hpp"

namespace texgrid::localize {

struct MotionEmConfig {
  int max_iterations = 30;
  int draws = 4;            ///< filter runs (seeds) per E-step
  /// Paths per filter run drawn by the smoother (forward filtering, backward simulation); 0: the
  /// ancestry of the final best particle (one path per run, each pose weighed by the scans up to it).
  std::size_t smoothed_paths = 8;
  /// Monte Carlo EM: each M-step's values scatter around the fixed point by the E-step's sampling
  /// noise (3-9% per iteration on the lab loop), so the result is the mean of the last `averaged`
  /// iterations' values, and EM has converged when that mean moves by no more than `tolerance`
  /// (relative, every parameter) from the mean of the `averaged` iterations before them.
  int averaged = 5;
  double tolerance = 0.05;
  /// The M-step maximizes the expected complete-data likelihood of the model the E-step's filter
  /// samples from: the true motion given the odometry (MotionFitConfig::spreads_from_reference off).
  MotionFitConfig fit;
};

struct MotionEmIteration {
  std::vector<std::pair<std::string, double>> parameters;  ///< fitted at this iteration
  double log_likelihood = 0.0;  ///< of the odometry against the localized trajectory, fitted
  double max_change = 0.0;      ///< largest relative change of a parameter from the previous model
  double mean_weight_near_mean = 0.0;  ///< the filter's own fit measure over the run (convergence sanity)
};

struct MotionEmResult {
  /// The last M-step's fit with the parameters (config, parameters), log-likelihood and residuals
  /// of the mean over the last MotionEmConfig::averaged iterations, on the last E-step's paths.
  MotionFit fit;
  std::vector<MotionEmIteration> iterations;
  bool converged = false;
};

/// One log of a calibration: its map's sensor model (which keeps a pointer to the map), the
/// tracking start. Several logs of one robot pool their increments in each M-step.
struct MotionEmLog {
  const formats::RobotLog* log = nullptr;
  const formats::Grid2D* map = nullptr;
  const SensorModel* sensor = nullptr;
  formats::Pose2 start;
};

/// Runs EM from config.motion over every log, pooling their increments in each M-step.
Result<MotionEmResult> calibrate_motion_em(std::string_view model, std::span<const MotionEmLog> logs,
                                           const LocalizerConfig& config, std::uint64_t seed,
                                           const MotionEmConfig& em = {});

/// Runs EM from config.motion on the log (tracking from `start`, or config.global). kUsage for an
/// unknown model; kBadInput when the filter's trajectory gives the fit too few increments.
Result<MotionEmResult> calibrate_motion_em(std::string_view model, const formats::RobotLog& log,
                                           const formats::Grid2D& map, const SensorModel& sensor,
                                           const LocalizerConfig& config, const formats::Pose2& start,
                                           std::uint64_t seed, const MotionEmConfig& em = {});

}  // namespace texgrid::localize
