// Pairwise registration without a guess (global_align.hpp).
#include "pipeline/register/global/global_align.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "formats/cloud_ops.hpp"
#include "pipeline/register/global/robust_estimate.hpp"

namespace texgrid::pipeline::global {

double feature_voxel(const formats::ColorCloud& cloud, std::size_t target_points) {
  if (cloud.size() <= target_points || target_points == 0) return 0.0;
  Eigen::Vector3f mn = Eigen::Vector3f::Constant(1e30F), mx = Eigen::Vector3f::Constant(-1e30F);
  for (const auto& p : cloud.points)
    if (p.allFinite()) mn = mn.cwiseMin(p), mx = mx.cwiseMax(p);
  const double extent = std::max(1e-3, static_cast<double>((mx - mn).maxCoeff()));
  // A surface thinned to voxel v keeps about area / v² points: start at extent / sqrt(target), then
  // correct by the square root of the count's ratio a few times.
  double v = extent / std::sqrt(static_cast<double>(target_points));
  for (int it = 0; it < 5; ++it) {
    const auto n = formats::voxel_downsample(cloud, v).size();
    const double ratio = static_cast<double>(n) / static_cast<double>(target_points);
    if (ratio > 0.85 && ratio < 1.15) break;
    v *= std::sqrt(std::max(ratio, 1e-3));
  }
  return v;
}

ScanFeatures scan_features(const formats::ColorCloud& cloud, double voxel_m, const GlobalPairConfig& config) {
  const formats::ColorCloud thinned = voxel_m > 0.0 ? formats::voxel_downsample(cloud, voxel_m) : cloud;
  ScanFeatures f = compute_fpfh(thinned.points, config.normal_radius_factor * voxel_m, config.feature_radius_factor * voxel_m);
  f.voxel_m = voxel_m;
  return f;
}

namespace {

/// The robust estimate over matched points (source -> target).
GlobalEstimate estimate_from_matches(const std::vector<Eigen::Vector3f>& source_points,
                                     const std::vector<Eigen::Vector3f>& target_points,
                                     const std::vector<std::pair<std::size_t, std::size_t>>& matches,
                                     const GlobalPairConfig& config, double noise_bound_m) {
  GlobalEstimate out;
  out.matches = matches.size();
  std::vector<Eigen::Vector3d> a, b;
  for (const auto& [s, t] : matches) {
    a.push_back(source_points[s].cast<double>());
    b.push_back(target_points[t].cast<double>());
  }
  RobustConfig robust;
  robust.noise_bound_m = noise_bound_m;
  robust.upright = config.upright;
  const auto estimate = robust_estimate(a, b, robust);
  out.clique = estimate.clique_size;
  out.inliers = estimate.inliers;
  out.T_target_source = estimate.T_target_source;
  if (!estimate.ok || estimate.inliers < config.min_inliers)
    out.failure = fmt::format("{} consistent feature matches of {} (need {})", estimate.inliers, out.matches,
                              config.min_inliers);
  return out;
}

}  // namespace

GlobalEstimate estimate_from_features(const ScanFeatures& target, const ScanFeatures& source,
                                      const GlobalPairConfig& config) {
  return estimate_from_matches(source.points, target.points,
                               feature_matches(source.features, target.features, config.mutual_only), config,
                               config.noise_factor * std::max(source.voxel_m, target.voxel_m));
}

GlobalEstimate estimate_from_image_features(const ImageFeatures& target, const ImageFeatures& source,
                                            const GlobalPairConfig& config, double ratio, double noise_bound_m) {
  return estimate_from_matches(source.points, target.points, image_matches(source, target, ratio), config, noise_bound_m);
}

GlobalPairResult register_pair_without_guess(const PreparedCloud& target, const PreparedCloud& source,
                                             const ScanFeatures& target_features, const ScanFeatures& source_features,
                                             const GlobalPairConfig& global_config, const PairConfig& pair_config) {
  GlobalPairResult out;
  out.estimate = estimate_from_features(target_features, source_features, global_config);
  if (!out.estimate.ok()) {
    out.refined.failure = "no estimate: " + out.estimate.failure;
    return out;
  }
  out.refined = align_prepared(target, source, out.estimate.T_target_source, pair_config);
  return out;
}

}  // namespace texgrid::pipeline::global
