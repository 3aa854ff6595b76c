#include "localize/core/motion_em.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace texgrid::localize {
namespace {

/// Each fitted parameter's mean over iterations [from, to) (the names of the first of them).
std::vector<std::pair<std::string, double>> averaged_parameters(const std::vector<MotionEmIteration>& iterations,
                                                                std::size_t from, std::size_t to) {
  auto out = iterations[from].parameters;
  for (auto& [name, value] : out) {
    double sum = 0.0;
    for (std::size_t i = from; i < to; ++i)
      for (const auto& [n, v] : iterations[i].parameters)
        if (n == name) sum += v;
    value = sum / double(to - from);
  }
  return out;
}

}  // namespace

Result<MotionEmResult> calibrate_motion_em(std::string_view model, const formats::RobotLog& log,
                                           const formats::Grid2D& map, const SensorModel& sensor,
                                           const LocalizerConfig& config, const formats::Pose2& start,
                                           std::uint64_t seed, const MotionEmConfig& em) {
  const MotionEmLog one{&log, &map, &sensor, start};
  return calibrate_motion_em(model, std::span<const MotionEmLog>(&one, 1), config, seed, em);
}

Result<MotionEmResult> calibrate_motion_em(std::string_view model, std::span<const MotionEmLog> logs,
                                           const LocalizerConfig& config, std::uint64_t seed,
                                           const MotionEmConfig& em) {
  if (!make_motion_model(model, config.motion)) return Error{ErrorCode::kUsage, fmt::format("unknown motion model '{}'", model)};
  if (logs.empty()) return BadInput("calibrate_motion_em: no log");
  for (const auto& l : logs)
    if (l.log == nullptr || l.map == nullptr || l.sensor == nullptr || l.log->scans.empty())
      return BadInput("calibrate_motion_em: a log has no scans");
  MotionEmResult result;
  std::vector<std::pair<std::string, double>> averaged;
  std::vector<MotionSample> last_samples;
  LocalizerConfig current = config;
  current.smoothed_paths = em.smoothed_paths;
  current.filter.keep_lineage = true;
  current.filter.widening.enabled = false;  // the E-step samples the model it fits (the smoother's density)
  for (int iteration = 0; iteration < std::max(em.max_iterations, 1); ++iteration) {
    // E-step: paths drawn from the posterior over paths given every scan (a Monte Carlo E-step).
    // The weighted mean would not do: it leans on the model's own prior, so its residuals shrink
    // with the model and EM collapses onto the odometry. Several runs (filter seeds) per
    // iteration and several paths per run: less Monte Carlo noise in the M-step.
    const auto motion = make_motion_model(model, current.motion);
    std::vector<MotionSample> samples;
    double near = 0.0;
    std::size_t steps = 0;
    for (std::size_t l = 0; l < logs.size(); ++l) {
      for (int draw = 0; draw < std::max(em.draws, 1); ++draw) {
        const std::uint64_t run_seed = seed + std::uint64_t(draw) * 7919u + std::uint64_t(l) * 104729u;
        const auto run = run_localization(*logs[l].log, *logs[l].map, *motion, *logs[l].sensor, current,
                                          logs[l].start, run_seed);
        std::vector<formats::Pose2> odometry;
        for (const auto& s : run.steps) {
          odometry.push_back(s.odometry);
          near += s.weight_near_mean;
        }
        steps += run.steps.size();
        std::vector<std::vector<formats::Pose2>> paths = run.smoothed;
        if (paths.empty()) {
          auto& best = paths.emplace_back();
          for (const auto& p : run.best) best.push_back(formats::to_pose2(p.pose));
        }
        for (const auto& path : paths) {
          const auto drawn = motion_samples(odometry, path);
          samples.insert(samples.end(), drawn.begin(), drawn.end());
        }
      }
    }
    // M-step: the maximum-likelihood noise terms of the odometry against those paths.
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
    // The mean of the last `averaged` iterations against the mean of those before them.
    const std::size_t k = std::size_t(std::max(em.averaged, 1)), n = result.iterations.size();
    averaged = averaged_parameters(result.iterations, n - std::min(n, k), n);
    last_samples = std::move(samples);
    if (n >= 2 * k) {
      const auto before = averaged_parameters(result.iterations, n - 2 * k, n - k);
      double change = 0.0;
      for (std::size_t j = 0; j < averaged.size(); ++j) {
        const double scale = std::max(std::abs(before[j].second), std::abs(averaged[j].second));
        if (scale > 0.0) change = std::max(change, std::abs(averaged[j].second - before[j].second) / scale);
      }
      if (change <= em.tolerance) {
        result.converged = true;
        break;
      }
    }
  }
  for (const auto& [name, value] : averaged)
    if (auto st = set_motion_parameter(result.fit.config, name, value); !st) return st.error();
  result.fit.parameters = averaged;
  auto ll = motion_log_likelihood(model, last_samples, result.fit.config, em.fit);
  auto residuals = motion_residuals(model, last_samples, result.fit.config, em.fit);
  if (!ll) return ll.error();
  if (!residuals) return residuals.error();
  result.fit.log_likelihood = *ll;
  result.fit.residuals = std::move(residuals).value();
  return result;
}

}  // namespace texgrid::localize
