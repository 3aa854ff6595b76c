#include <cmath>

#include "localize/core/laser_models.hpp"

namespace texgrid::localize {
namespace {

double nominal_range(const LaserModelConfig& c) { return c.max_range > 0.0 ? c.max_range : 30.0; }

}  // namespace

void LaserModel::log_likelihood(const Observation& z, std::span<const formats::Pose2> poses,
                                std::span<double> out) const {
  const BeamSet beams = select_beams(*z.laser, config_);
  for (std::size_t i = 0; i < poses.size(); ++i) out[i] = config_.likelihood_scale * score(beams, poses[i]);
}

double LaserModel::terms(const Observation& z) const {
  return z.laser == nullptr ? 1.0 : double(std::min(config_.beams, z.laser->ranges.size()));
}

LikelihoodFieldModel::LikelihoodFieldModel(const formats::Grid2D& grid, LaserModelConfig config)
    : LaserModel(config), grid_(&grid) {
  const auto distance = distance_to_occupied(grid, config_.max_distance);
  const double rand = config_.z_rand / nominal_range(config_);
  const auto log_p = [&](double d) {
    return float(std::log(config_.z_hit * std::exp(log_gaussian(d, config_.sigma_hit)) + rand));
  };
  log_p_.resize(distance.size());
  for (std::size_t i = 0; i < distance.size(); ++i) log_p_[i] = log_p(distance[i]);
  log_p_outside_ = log_p(config_.max_distance);
}

double LikelihoodFieldModel::score(const BeamSet& beams, const formats::Pose2& pose) const {
  const auto& g = *grid_;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double inv_res = 1.0 / g.resolution;
  // End points in cell units relative to the map origin: robot frame -> world -> grid.
  const double ox = (pose.x - g.origin.x()) * inv_res, oy = (pose.y - g.origin.y()) * inv_res;
  const double cr = c * inv_res, sr = s * inv_res;
  const std::size_t hits = beams.end_x.size();
  // No-return beams score the same for every pose; kept so the recovery averages see every beam.
  double sum = double(beams.size() - hits) * std::log(config_.z_max);
  for (std::size_t k = 0; k < hits; ++k) {
    const double gx = ox + cr * beams.end_x[k] - sr * beams.end_y[k];
    const double gy = oy + sr * beams.end_x[k] + cr * beams.end_y[k];
    // Truncation equals floor for gx, gy >= 0; the negative side is out of the map anyway.
    const bool inside = gx >= 0.0 && gy >= 0.0 && gx < double(g.width) && gy < double(g.height);
    sum += inside ? log_p_[std::size_t(int(gy)) * std::size_t(g.width) + std::size_t(int(gx))] : log_p_outside_;
  }
  return sum;
}

}  // namespace texgrid::localize
