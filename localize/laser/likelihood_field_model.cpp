#include <algorithm>
#include <cmath>

#include "localize/laser/laser_models.hpp"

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
  // One entry per cell, then one for every end point off the map (the loop indexes it branch-free).
  log_p_.resize(distance.size() + 1);
  for (std::size_t i = 0; i < distance.size(); ++i) log_p_[i] = log_p(distance[i]);
  log_p_outside_ = log_p(config_.max_distance);
  log_p_.back() = log_p_outside_;
  log_z_max_ = std::log(config_.z_max);
}

double LikelihoodFieldModel::score(const BeamSet& beams, const formats::Pose2& pose) const {
  const auto& g = *grid_;
  // One sin/cos per particle; the per-beam work is in float, in cell units relative to the map
  // origin: robot frame -> world -> grid.
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double inv_res = 1.0 / g.resolution;
  const float ox = float((pose.x - g.origin.x()) * inv_res), oy = float((pose.y - g.origin.y()) * inv_res);
  const float cr = float(c * inv_res), sr = float(s * inv_res);
  const float width = float(g.width), height = float(g.height);
  const int stride = g.width, off_map = int(log_p_.size() - 1);
  const float* ex = beams.end_x_f.data();
  const float* ey = beams.end_y_f.data();
  const float* table = log_p_.data();
  const std::size_t hits = beams.end_x_f.size();
  float sum = 0.0f;
  // Blocks of beams in two passes: cell indices (branch-free, vectorized), then the lookups.
  constexpr std::size_t kBlock = 64;
  int cell[kBlock];
  for (std::size_t begin = 0; begin < hits; begin += kBlock) {
    const std::size_t n = std::min(kBlock, hits - begin);
    for (std::size_t k = 0; k < n; ++k) {
      const float gx = ox + cr * ex[begin + k] - sr * ey[begin + k];
      const float gy = oy + sr * ex[begin + k] + cr * ey[begin + k];
      const bool inside = (gx >= 0.0f) & (gy >= 0.0f) & (gx < width) & (gy < height);
      // Clamped before the conversion so that it is defined for any pose (NaN goes to 0);
      // truncation equals floor for the non-negative values that are inside.
      const int ix = int(std::min(std::max(0.0f, gx), width - 1.0f));
      const int iy = int(std::min(std::max(0.0f, gy), height - 1.0f));
      cell[k] = inside ? iy * stride + ix : off_map;
    }
    for (std::size_t k = 0; k < n; ++k) sum += table[cell[k]];
  }
  // No-return beams score the same for every pose; kept so the recovery averages see every beam.
  return double(sum) + double(beams.size() - hits) * log_z_max_;
}

}  // namespace texgrid::localize
