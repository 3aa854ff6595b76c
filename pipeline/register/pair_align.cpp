// Pairwise alignment, coarse to fine, and the figures that say whether to trust it.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "formats/cloud_ops.hpp"
#include "pipeline/register/cloud_metrics.hpp"
#include "pipeline/register/pcl_backend.hpp"
#include "pipeline/register/registration.hpp"

namespace texgrid::pipeline {

std::optional<RegistrationMethod> parse_registration_method(std::string_view name) {
  if (name == "gicp") return RegistrationMethod::kGicp;
  if (name == "ndt") return RegistrationMethod::kNdt;
  if (name == "icp") return RegistrationMethod::kIcp;
  return std::nullopt;
}

std::string_view registration_method_name(RegistrationMethod method) {
  switch (method) {
    case RegistrationMethod::kGicp: return "gicp";
    case RegistrationMethod::kNdt: return "ndt";
    case RegistrationMethod::kIcp: return "icp";
  }
  return "gicp";
}

double estimate_overlap(const formats::ColorCloud& target, const formats::ColorCloud& source,
                        const formats::Pose3& T_target_source, double radius_m) {
  const detail::NeighborGrid grid(target.points, radius_m);
  return detail::measure_pair(grid, source, T_target_source, radius_m, radius_m).overlap;
}

namespace {

constexpr std::size_t kMinLevelPoints = 20;

/// Why a result must not be trusted, or empty.
std::string judge(const RegistrationResult& r, const formats::Pose3& guess, const PairConfig& config) {
  if (!r.T_target_source.matrix().allFinite()) return "diverged (non-finite transform)";
  const formats::Pose3 correction = guess.inverse() * r.T_target_source;
  const double dt = correction.translation().norm();
  const double da = Eigen::AngleAxisd(correction.linear()).angle();
  if (dt > config.max_correction_m || da > config.max_correction_rad)
    return fmt::format("diverged (moved {:.2f} m / {:.1f} deg from the initial pose)", dt, da * 180.0 / M_PI);
  if (r.fitness < config.min_fitness)
    return fmt::format("fitness {:.3f} under the threshold {:.3f} (too little overlap?)", r.fitness, config.min_fitness);
  return {};
}

}  // namespace

RegistrationResult align_pair(const formats::ColorCloud& target, const formats::ColorCloud& source,
                              const formats::Pose3& guess, const PairConfig& config) {
  RegistrationResult result;
  result.T_target_source = guess;
  if (target.size() < kMinLevelPoints || source.size() < kMinLevelPoints) {
    result.failure = fmt::format("too few points (target {}, source {})", target.size(), source.size());
    return result;
  }
  formats::Pose3 T = guess;
  bool last_converged = false;
  for (const double level : config.levels_m) {
    formats::ColorCloud t = formats::voxel_downsample(target, level);
    const formats::ColorCloud s = formats::voxel_downsample(source, level);
    if (t.size() < kMinLevelPoints || s.size() < kMinLevelPoints) continue;  // level too coarse for these clouds
    if (config.method == RegistrationMethod::kIcp) t.normals = detail::estimate_normals(t, 16);
    const detail::LevelParams params{config.method, level, config.correspondence_factor * level,
                                     config.max_iterations};
    const auto aligned = detail::align_level(t, s, T, params);
    result.iterations += aligned.iterations;
    last_converged = aligned.converged;
    if (aligned.T_target_source.matrix().allFinite()) T = aligned.T_target_source;
  }
  result.T_target_source = T;
  result.converged = last_converged;
  const double finest = config.levels_m.empty() ? 0.05 : *std::min_element(config.levels_m.begin(), config.levels_m.end());
  const double inlier_m = config.inlier_factor * finest;
  const detail::NeighborGrid grid(target.points, 2.0 * inlier_m);
  const auto m = detail::measure_pair(grid, source, T, inlier_m, 2.0 * inlier_m);
  result.fitness = m.fitness;
  result.rmse_m = m.rmse_m;
  result.overlap = m.overlap;
  result.inliers = m.inliers;
  result.information = m.information;
  result.failure = judge(result, guess, config);
  if (result.failure.empty() && !result.converged) result.failure = "did not converge";
  return result;
}

}  // namespace texgrid::pipeline
