#pragma once
// A motion model learned without reference poses: the expectation-maximization of Eliazar & Parr,
// "Learning probabilistic motion models for mobile robots" (ICML 2004, section 4): localize with
// the current model (E-step: the filter's trajectory stands in for the unknown true path), fit the
// model's noise terms to the odometry against that trajectory (M-step: motion_fit), repeat until
// the parameters settle.
#include <cstdint>
#include <string_view>
#include <vector>

#include "formats/grid2d.hpp"
#include "formats/robot_log.hpp"
#include "formats/status.hpp"
#include "localize/core/localization_run.hpp"
#include "localize/core/motion_fit.hpp"

namespace texgrid::localize {

struct MotionEmConfig {
  int max_iterations = 25;
  int draws = 4;            ///< filter runs (seeds) per E-step
  double tolerance = 0.05;  ///< converged when no fitted parameter moves by more than this fraction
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
  MotionFit fit;                              ///< the last M-step
  std::vector<MotionEmIteration> iterations;
  bool converged = false;
};

/// Runs EM from config.motion on the log (tracking from `start`, or config.global). kUsage for an
/// unknown model; kBadInput when the filter's trajectory gives the fit too few increments.
Result<MotionEmResult> calibrate_motion_em(std::string_view model, const formats::RobotLog& log,
                                           const formats::Grid2D& map, const SensorModel& sensor,
                                           const LocalizerConfig& config, const formats::Pose2& start,
                                           std::uint64_t seed, const MotionEmConfig& em = {});

}  // namespace texgrid::localize
