#include "localize/core/motion_em.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace texgrid::localize {

Result<MotionEmResult> calibrate_motion_em(std::string_view model, const formats::RobotLog& log,
                                           const formats::Grid2D& map, const SensorModel& sensor,
                                           const LocalizerConfig& config, const formats::Pose2& start,
                                           std::uint64_t seed, const MotionEmConfig& em) {
  if (!make_motion_model(model, config.motion)) return Error{ErrorCode::kUsage, fmt::format("unknown motion model '{}'", model)};
  if (log.scans.empty()) return BadInput("calibrate_motion_em: the log has no scans");
  MotionEmResult result;
  LocalizerConfig current = config;
  for (int iteration = 0; iteration < std::max(em.max_iterations, 1); ++iteration) {
    // E-step: the ancestry of the final best particle, one draw from the posterior over paths (a
    // Monte Carlo E-step). The weighted mean would not do: it leans on the model's own prior, so
    // its residuals shrink with the model and EM collapses onto the odometry.
    // Several runs (filter seeds) per iteration: more draws, less Monte Carlo noise in the M-step.
    const auto motion = make_motion_model(model, current.motion);
    std::vector<MotionSample> samples;
    double near = 0.0;
    std::size_t steps = 0;
    for (int draw = 0; draw < std::max(em.draws, 1); ++draw) {
      const auto run = run_localization(log, map, *motion, sensor, current, start, seed + std::uint64_t(draw) * 7919u);
      std::vector<formats::Pose2> odometry, localized;
      for (std::size_t k = 0; k < run.steps.size(); ++k) {
        odometry.push_back(run.steps[k].odometry);
        localized.push_back(formats::to_pose2(run.best[k].pose));
        near += run.steps[k].weight_near_mean;
      }
      steps += run.steps.size();
      const auto drawn = motion_samples(odometry, localized);
      samples.insert(samples.end(), drawn.begin(), drawn.end());
    }
    // M-step: the maximum-likelihood noise terms of the odometry against those trajectories.
    auto fit = fit_motion_model(model, samples, current.motion, em.fit);
    if (!fit) return fit.error();
    MotionEmIteration record{fit->parameters, fit->log_likelihood, 0.0, near / double(std::max<std::size_t>(steps, 1))};
    for (const auto& [name, value] : fit->parameters) {
      const double before = motion_parameter(current.motion, name);
      const double scale = std::max(std::abs(before), std::abs(value));
      if (scale > 0.0) record.max_change = std::max(record.max_change, std::abs(value - before) / scale);
    }
    current.motion = fit->config;
    result.iterations.push_back(std::move(record));
    result.fit = std::move(fit).value();
    if (result.iterations.back().max_change <= em.tolerance) {
      result.converged = true;
      break;
    }
  }
  return result;
}

}  // namespace texgrid::localize
