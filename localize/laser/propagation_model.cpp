#include <algorithm>
#include <cmath>
#include <limits>

#include "localize/laser/laser_models.hpp"

namespace texgrid::localize {

PropagationModel::PropagationModel(const formats::Grid2D& grid, LaserModelConfig config)
    : LaserModel(config), grid_(&grid) {
  // P_stop(x) = 1 - (1 - p)^(x / res) for a cell whose full crossing stops the beam with
  // probability p (its occupancy belief): log of the pass probability is linear in x.
  log_pass_.resize(grid.cells.size());
  const bool has_p = grid.occupancy_probability.size() == grid.cells.size();
  for (std::size_t i = 0; i < grid.cells.size(); ++i) {
    double p = config_.p_stop_unknown;
    if (has_p) {
      p = grid.occupancy_probability[i];
    } else if (grid.cells[i] == formats::Cell::kOccupied) {
      p = config_.p_stop_occupied;
    } else if (grid.cells[i] == formats::Cell::kFree) {
      p = config_.p_stop_free;
    }
    p = std::clamp(p, 1e-4, 1.0 - 1e-6);
    log_pass_[i] = float(std::log1p(-p) / grid.resolution);
  }
}

double PropagationModel::score(const BeamSet& beams, const formats::Pose2& pose) const {
  const double co = std::cos(pose.yaw), si = std::sin(pose.yaw);
  const double ox = pose.x + co * beams.origin_x - si * beams.origin_y;
  const double oy = pose.y + si * beams.origin_x + co * beams.origin_y;
  double sum = 0.0;
  for (std::size_t k = 0; k < beams.size(); ++k) {
    const double dc = co * beams.cos_b[k] - si * beams.sin_b[k];
    const double ds = si * beams.cos_b[k] + co * beams.sin_b[k];
    sum += std::log(beam_likelihood(ox, oy, dc, ds, beams.range[k], beams.no_return[k], beams.max_range));
  }
  return sum;
}

double PropagationModel::beam_likelihood(double x, double y, double cos_a, double sin_a, double range,
                                         bool no_return, double max_range) const {
  const auto& g = *grid_;
  const auto& c = config_;
  const double sigma = c.sigma_hit, window = 4.0 * sigma;
  const double t_end = no_return ? max_range : std::min(range + window, max_range);
  // Amanatides-Woo traversal: each cell with the length the beam travels inside it.
  int ix = int(std::floor((x - g.origin.x()) / g.resolution));
  int iy = int(std::floor((y - g.origin.y()) / g.resolution));
  const double inf = std::numeric_limits<double>::infinity();
  const int step_x = cos_a > 0 ? 1 : -1, step_y = sin_a > 0 ? 1 : -1;
  const double dx = std::abs(cos_a) > 1e-12 ? g.resolution / std::abs(cos_a) : inf;
  const double dy = std::abs(sin_a) > 1e-12 ? g.resolution / std::abs(sin_a) : inf;
  double t_max_x = dx == inf ? inf : (g.origin.x() + (ix + (cos_a > 0 ? 1 : 0)) * g.resolution - x) / cos_a;
  double t_max_y = dy == inf ? inf : (g.origin.y() + (iy + (sin_a > 0 ? 1 : 0)) * g.resolution - y) / sin_a;
  double t_enter = 0.0, log_pass = 0.0, stop_density = 0.0;
  while (g.in_bounds(ix, iy) && t_enter < t_end && log_pass > -30.0) {
    const double t_exit = std::min({t_max_x, t_max_y, t_end});
    const double len = t_exit - t_enter;
    const double k = log_pass_[std::size_t(iy) * g.width + ix];
    if (!no_return && t_exit >= range - window) {
      // P(stops in this cell) = P_stop * prod of the passes before; reading ~ N(d_j, sigma^2).
      const double p_stop = -std::expm1(len * k);
      stop_density += std::exp(log_pass) * p_stop * std::exp(log_gaussian(range - (t_enter + 0.5 * len), sigma));
    }
    log_pass += len * k;
    t_enter = t_exit;
    if (t_max_x < t_max_y) {
      ix += step_x, t_max_x += dx;
    } else {
      iy += step_y, t_max_y += dy;
    }
  }
  const double rand = c.z_rand / max_range;
  if (no_return) return c.z_max * std::exp(log_pass) + rand;
  return c.z_hit * stop_density + rand;
}

}  // namespace texgrid::localize
