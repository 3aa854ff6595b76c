// Pairwise alignment, coarse to fine, and the figures that say whether to trust it.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "formats/cloud_ops.hpp"
#include "pipeline/register/cloud_metrics.hpp"
#include "pipeline/register/gicp.hpp"
#include "pipeline/register/pcl_backend.hpp"
#include "pipeline/register/registration.hpp"

namespace texgrid::pipeline {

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

double finest_level(const PairConfig& config) {
  return config.levels_m.empty() ? 0.05 : config.levels_m[finest_level_index(config)];
}

double inlier_distance(const PairConfig& config) { return config.inlier_factor * finest_level(config); }

}  // namespace

std::size_t source_stride(std::size_t n, const PairConfig& config) {
  const std::size_t cap = config.max_source_points;
  return cap > 0 && n > cap ? (n + cap - 1) / cap : 1;
}

std::size_t finest_level_index(const PairConfig& config) {
  const auto& levels = config.levels_m;
  return static_cast<std::size_t>(std::min_element(levels.begin(), levels.end()) - levels.begin());  // 0 if empty
}

std::shared_ptr<const detail::NeighborGrid> figures_grid(const formats::ColorCloud& cloud, const PairConfig& config) {
  return std::make_shared<const detail::NeighborGrid>(cloud.points, 2.0 * inlier_distance(config));
}

PreparedCloud prepare_cloud(formats::ColorCloud cloud, const PairConfig& config) {
  PreparedCloud out;
  out.cloud = std::move(cloud);
  for (const double level : config.levels_m)
    out.levels.push_back(std::make_shared<const detail::LevelCloud>(
        detail::make_level(out.cloud, level, config.correspondence_factor * level)));
  out.figures = figures_grid(out.cloud, config);
  return out;
}

namespace {

/// The prepared level of edge `voxel_m`, or one made now.
std::shared_ptr<const detail::LevelCloud> level_of(const PreparedCloud& c, double voxel_m, const PairConfig& config) {
  for (const auto& l : c.levels)
    if (std::abs(l->voxel_m - voxel_m) < 1e-9 && l->grid->max_radius_m() >= config.correspondence_factor * voxel_m - 1e-9)
      return l;
  return std::make_shared<const detail::LevelCloud>(
      detail::make_level(c.cloud, voxel_m, config.correspondence_factor * voxel_m));
}

struct LevelOutcome {
  formats::Pose3 T_target_source = formats::Pose3::Identity();
  bool converged = false;
  int iterations = 0;
  std::optional<detail::Matrix6d> information;  ///< GICP / ICP: the cost's own Hessian
  std::optional<detail::DegeneracyAnalysis> degeneracy;  ///< GICP / ICP: of `information`
  bool out_of_iterations = false;  ///< GICP / ICP: stopped by max_iterations, the pose still usable
  bool moved_beyond = false;       ///< GICP / ICP: stopped by PairConfig::stop_beyond_m / _rad
};

/// One level: our Gauss-Newton GICP / point-to-plane ICP, or PCL's NDT.
LevelOutcome align_one_level(const detail::LevelCloud& t, const detail::LevelCloud& s, const formats::Pose3& T,
                             const PairConfig& config, bool finest) {
  const double max_corr = config.correspondence_factor * t.voxel_m;
  if (config.method == RegistrationMethod::kNdt) {
    formats::ColorCloud tc, sc;
    tc.points = t.points;
    sc.points = s.points;
    const auto r = detail::align_level(tc, sc, T, {config.method, t.voxel_m, max_corr, config.max_iterations});
    return {r.T_target_source, r.converged, r.iterations, std::nullopt, std::nullopt};
  }
  detail::GaussNewtonParams params;
  params.model = config.method == RegistrationMethod::kGicp ? detail::ErrorModel::kPlaneToPlane
                                                            : detail::ErrorModel::kPointToPlane;
  params.max_correspondence_m = max_corr;
  params.match_facing = config.match_facing;
  params.max_iterations = config.max_iterations;
  params.source_stride = source_stride(s.size(), config);
  // The coarse levels find the basin and must move far; the finest level fixes the pose, and there
  // a far correspondence is an outlier and a weak direction is noise.
  if (finest) {
    params.robust_scale_m = config.robust_factor * t.voxel_m;
    params.degeneracy.min_eigenvalue_ratio = config.degenerate_ratio;
  } else if (config.coarse_step_fraction > 0.0) {
    // A coarse level only has to land within the next level's reach (its correspondence distance,
    // several of its voxels): steps of a small fraction of its own voxel change nothing there.
    params.translation_eps_m = std::max(params.translation_eps_m, config.coarse_step_fraction * t.voxel_m);
    params.rotation_eps_rad = std::max(params.rotation_eps_rad, config.coarse_step_fraction * t.voxel_m);  // per metre of lever
  }
  params.stop_beyond_m = config.stop_beyond_m;
  params.stop_beyond_rad = config.stop_beyond_rad;
  const auto r = detail::align_gauss_newton(t, s, T, params);
  return {r.T_target_source, r.converged, r.iterations, r.information, r.degeneracy, r.out_of_iterations,
          r.moved_beyond};
}

/// The levels of `config`, coarse to fine (the first `max_levels` of them), from the guess.
LevelOutcome align_levels(const PreparedCloud& target, const PreparedCloud& source, const formats::Pose3& guess,
                          const PairConfig& config, std::size_t max_levels) {
  LevelOutcome out{guess, false, 0, std::nullopt, std::nullopt};
  for (std::size_t l = 0; l < config.levels_m.size() && l < max_levels; ++l) {
    const auto t = level_of(target, config.levels_m[l], config), s = level_of(source, config.levels_m[l], config);
    if (t->size() < kMinLevelPoints || s->size() < kMinLevelPoints) continue;  // level too coarse for these clouds
    const auto aligned = align_one_level(*t, *s, out.T_target_source, config, l == finest_level_index(config));
    out.iterations += aligned.iterations;
    out.converged = aligned.converged;
    out.information = aligned.information;
    out.degeneracy = aligned.degeneracy;
    out.out_of_iterations = aligned.out_of_iterations;
    out.moved_beyond = aligned.moved_beyond;
    if (aligned.T_target_source.matrix().allFinite()) out.T_target_source = aligned.T_target_source;
    if (aligned.moved_beyond) break;
  }
  return out;
}

}  // namespace

formats::Pose3 align_coarse(const PreparedCloud& target, const PreparedCloud& source, const formats::Pose3& guess,
                            const PairConfig& config) {
  return align_levels(target, source, guess, config, 1).T_target_source;
}

RegistrationResult align_prepared(const PreparedCloud& target, const PreparedCloud& source,
                                  const formats::Pose3& guess, const PairConfig& config) {
  RegistrationResult result;
  result.T_target_source = guess;
  if (target.cloud.size() < kMinLevelPoints || source.cloud.size() < kMinLevelPoints) {
    result.failure = fmt::format("too few points (target {}, source {})", target.cloud.size(), source.cloud.size());
    return result;
  }
  const auto aligned = align_levels(target, source, guess, config, config.levels_m.size());
  const formats::Pose3& T = aligned.T_target_source;
  result.T_target_source = T;
  result.converged = aligned.converged;
  result.iterations = aligned.iterations;
  if (aligned.moved_beyond) {
    result.failure = "moved beyond the stop distance";
    return result;
  }
  const double inlier_m = inlier_distance(config);
  const auto grid = target.figures && target.figures->max_radius_m() >= 2.0 * inlier_m - 1e-9
                        ? target.figures
                        : figures_grid(target.cloud, config);
  const auto m = detail::measure_pair(*grid, source.cloud, T, inlier_m, 2.0 * inlier_m,
                                      source_stride(source.cloud.size(), config));
  result.fitness = m.fitness;
  result.rmse_m = m.rmse_m;
  result.overlap = m.overlap;
  result.inliers = m.inliers;
  // The pose graph weighs an edge by what its cost constrains: GICP's own Hessian says that a
  // planar scene does not fix an in-plane shift; the point-to-point figure would claim it does.
  result.information = aligned.information ? *aligned.information : m.information;
  const auto degeneracy = aligned.degeneracy ? *aligned.degeneracy
                                             : detail::analyze_degeneracy(result.information, {config.degenerate_ratio > 0.0 ? config.degenerate_ratio : detail::DegeneracyConfig{}.min_eigenvalue_ratio, 1.0});
  result.degenerate_directions = degeneracy.degenerate;
  result.degenerate = detail::describe_degenerate(degeneracy);
  result.smallest_eigenvalue = degeneracy.smallest;
  result.eigenvalue_ratio = degeneracy.largest > 0.0 ? degeneracy.smallest / degeneracy.largest : 0.0;
  result.failure = judge(result, guess, config);
  // out of iterations: reported as not converged, failed only by the judge's figures
  if (result.failure.empty() && !result.converged && !aligned.out_of_iterations) result.failure = "did not converge";
  return result;
}

RegistrationResult align_pair(const formats::ColorCloud& target, const formats::ColorCloud& source,
                              const formats::Pose3& guess, const PairConfig& config) {
  return align_prepared(prepare_cloud(target, config), prepare_cloud(source, config), guess, config);
}

}  // namespace texgrid::pipeline
