#include <algorithm>
#include <cmath>

#include "localize/laser/laser_models.hpp"

namespace texgrid::localize {

RayCaster::RayCaster(const formats::Grid2D& grid)
    : grid_(&grid), distance_(distance_to_occupied(grid, 1e6)) {}

double RayCaster::cast(double x, double y, double cos_a, double sin_a, double max_range) const {
  const auto& g = *grid_;
  const double inv_res = 1.0 / g.resolution;
  // Any point of this cell is at least d - sqrt(2) res from any point of an occupied cell, so a
  // step that long cannot skip one; near walls the step is half a cell.
  const double min_step = 0.5 * g.resolution, margin = std::sqrt(2.0) * g.resolution;
  double t = 0.0;
  while (t < max_range) {
    const int ix = int(std::floor((x + t * cos_a - g.origin.x()) * inv_res));
    const int iy = int(std::floor((y + t * sin_a - g.origin.y()) * inv_res));
    if (!g.in_bounds(ix, iy)) return max_range;
    const double d = distance_[std::size_t(iy) * g.width + ix];
    if (d <= 0.0) return t;
    t += std::max(d - margin, min_step);
  }
  return max_range;
}

BeamModel::BeamModel(const formats::Grid2D& grid, LaserModelConfig config) : LaserModel(config), caster_(grid) {}

double BeamModel::score(const BeamSet& beams, const formats::Pose2& pose) const {
  const auto& c = config_;
  const double co = std::cos(pose.yaw), si = std::sin(pose.yaw);
  const double ox = pose.x + co * beams.origin_x - si * beams.origin_y;
  const double oy = pose.y + si * beams.origin_x + co * beams.origin_y;
  const double max_range = beams.max_range;
  const double rand = c.z_rand / max_range;
  double sum = 0.0;
  for (std::size_t k = 0; k < beams.size(); ++k) {
    const double dc = co * beams.cos_b[k] - si * beams.sin_b[k];
    const double ds = si * beams.cos_b[k] + co * beams.sin_b[k];
    const double expected = caster_.cast(ox, oy, dc, ds, max_range);
    const double z = beams.no_return[k] ? max_range : beams.range[k];
    // Mixture of Probabilistic Robotics table 6.1: hit, short, max, random.
    double p = c.z_hit * std::exp(log_gaussian(z - expected, c.sigma_hit)) + rand;
    if (z < expected) p += c.z_short * c.lambda_short * std::exp(-c.lambda_short * z);
    if (beams.no_return[k]) p += c.z_max;
    sum += std::log(p);
  }
  return sum;
}

}  // namespace texgrid::localize
