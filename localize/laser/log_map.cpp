#include "localize/laser/log_map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace texgrid::localize {
namespace {

struct Ray {
  Eigen::Vector2d from, to;
  bool hit = false;  ///< ends on an obstacle
};

std::vector<Ray> log_rays(const formats::RobotLog& log, const LogMapConfig& c) {
  std::vector<Ray> rays;
  const std::size_t n = c.max_scans > 0 ? std::min(c.max_scans, log.scans.size()) : log.scans.size();
  for (std::size_t s = 0; s < n; ++s) {
    const auto& scan = log.scans[s];
    double max_range = scan.max_range;
    if (c.max_range > 0.0) max_range = max_range > 0.0 ? std::min(max_range, c.max_range) : c.max_range;
    const auto& lp = scan.laser_pose;
    for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
      const double r = scan.ranges[i];
      if (!(r > 0.0) || !std::isfinite(r)) continue;
      const bool hit = r < max_range;
      const double len = hit ? r : std::min(c.free_range, max_range);
      const double a = lp.yaw + scan.bearing(i);
      rays.push_back({{lp.x, lp.y}, {lp.x + len * std::cos(a), lp.y + len * std::sin(a)}, hit});
    }
  }
  return rays;
}

/// Bresenham's line from a to b; visits every cell but the last with `miss`, the last with `end`.
template <class Miss, class End>
void bresenham(Eigen::Vector2i a, const Eigen::Vector2i& b, Miss miss, End end) {
  const int dx = std::abs(b.x() - a.x()), dy = -std::abs(b.y() - a.y());
  const int sx = a.x() < b.x() ? 1 : -1, sy = a.y() < b.y() ? 1 : -1;
  int err = dx + dy;
  while (a != b) {
    miss(a);
    const int e2 = 2 * err;
    if (e2 >= dy) err += dy, a.x() += sx;
    if (e2 <= dx) err += dx, a.y() += sy;
  }
  end(a);
}

}  // namespace

Result<formats::Grid2D> map_from_log(const formats::RobotLog& log, const LogMapConfig& c) {
  if (log.scans.empty()) return BadInput("map_from_log: the log has no laser scans");
  const auto rays = log_rays(log, c);
  if (rays.empty()) return BadInput("map_from_log: the log's scans have no valid range reading");
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& r : rays) {
    lo = lo.cwiseMin(r.from).cwiseMin(r.to);
    hi = hi.cwiseMax(r.from).cwiseMax(r.to);
  }
  formats::Grid2D g;
  g.resolution = c.resolution;
  g.origin = lo - Eigen::Vector2d::Constant(c.margin);
  g.width = int(std::ceil((hi.x() - lo.x() + 2 * c.margin) / c.resolution)) + 1;
  g.height = int(std::ceil((hi.y() - lo.y() + 2 * c.margin) / c.resolution)) + 1;
  if (double(g.width) * g.height > 1e8) {
    return BadInput(fmt::format("map_from_log: the map would be {} x {} cells; raise the resolution", g.width, g.height));
  }
  std::vector<float> log_odds(std::size_t(g.width) * g.height, 0.f);
  const auto add = [&](const Eigen::Vector2i& cell, double v) {
    if (!g.in_bounds(cell.x(), cell.y())) return;
    auto& l = log_odds[std::size_t(cell.y()) * g.width + cell.x()];
    l = float(std::clamp(double(l) + v, c.log_odds_min, c.log_odds_max));
  };
  // Misses first, then hits: a wall cell grazed by other beams stays a wall.
  std::vector<Eigen::Vector2i> hits;
  for (const auto& r : rays) {
    bresenham(g.world_to_cell(r.from), g.world_to_cell(r.to), [&](const Eigen::Vector2i& cell) { add(cell, c.log_odds_miss); },
              [&](const Eigen::Vector2i& cell) {
                if (r.hit) hits.push_back(cell); else add(cell, c.log_odds_miss);
              });
  }
  for (const auto& cell : hits) add(cell, c.log_odds_hit);
  g.cells.resize(log_odds.size());
  g.occupancy_probability.resize(log_odds.size());
  for (std::size_t i = 0; i < log_odds.size(); ++i) {
    const double p = 1.0 / (1.0 + std::exp(-double(log_odds[i])));
    g.occupancy_probability[i] = float(p);
    g.cells[i] = p > c.occupied_thresh ? formats::Cell::kOccupied
                 : p < c.free_thresh   ? formats::Cell::kFree
                                       : formats::Cell::kUnknown;
  }
  return g;
}

LogSplit split_log(const formats::RobotLog& log, std::size_t stride) {
  stride = std::max<std::size_t>(stride, 2);
  LogSplit split{log, log};
  split.map.scans.clear(), split.track.scans.clear();
  for (std::size_t i = 0; i < log.scans.size(); ++i) (i % stride == 0 ? split.map : split.track).scans.push_back(log.scans[i]);
  return split;
}

}  // namespace texgrid::localize
