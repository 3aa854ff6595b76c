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
  const double log_no_return = std::log(config_.z_max);  // same for every pose: kept for the averages
  double sum = 0.0;
  for (std::size_t k = 0; k < beams.size(); ++k) {
    if (beams.no_return[k]) {
      sum += log_no_return;
      continue;
    }
    // End point: robot frame, then world frame.
    const double ex = beams.origin_x + beams.range[k] * beams.cos_b[k];
    const double ey = beams.origin_y + beams.range[k] * beams.sin_b[k];
    const double wx = pose.x + c * ex - s * ey, wy = pose.y + s * ex + c * ey;
    const int ix = int(std::floor((wx - g.origin.x()) * inv_res));
    const int iy = int(std::floor((wy - g.origin.y()) * inv_res));
    sum += g.in_bounds(ix, iy) ? log_p_[std::size_t(iy) * g.width + ix] : log_p_outside_;
  }
  return sum;
}

}  // namespace texgrid::localize
