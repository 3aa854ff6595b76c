#include "localize/laser/laser_beams.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace texgrid::localize {

BeamSet select_beams(const formats::LaserScan& scan, const LaserModelConfig& config) {
  BeamSet beams;
  const auto laser_in_robot = formats::between(scan.laser_pose, scan.robot_pose);
  beams.origin_x = laser_in_robot.x, beams.origin_y = laser_in_robot.y;
  beams.max_range = scan.max_range;
  if (config.max_range > 0.0) beams.max_range = scan.max_range > 0.0 ? std::min(scan.max_range, config.max_range) : config.max_range;
  const std::size_t n = scan.ranges.size();
  const std::size_t m = std::min(config.beams, n);
  for (auto* v : {&beams.range, &beams.cos_b, &beams.sin_b, &beams.end_x, &beams.end_y}) v->reserve(m);
  beams.end_x_f.reserve(m), beams.end_y_f.reserve(m), beams.no_return.reserve(m);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = m == 1 ? n / 2 : (k * (n - 1)) / (m - 1);
    const double r = scan.ranges[i];
    const double b = laser_in_robot.yaw + scan.bearing(i);
    beams.range.push_back(r);
    beams.cos_b.push_back(std::cos(b));
    beams.sin_b.push_back(std::sin(b));
    beams.no_return.push_back(!(r > 0.0) || !std::isfinite(r) || r >= beams.max_range);
    if (!beams.no_return.back()) {
      beams.end_x.push_back(beams.origin_x + r * beams.cos_b.back());
      beams.end_y.push_back(beams.origin_y + r * beams.sin_b.back());
      beams.end_x_f.push_back(float(beams.end_x.back()));
      beams.end_y_f.push_back(float(beams.end_y.back()));
    }
  }
  return beams;
}

std::vector<float> distance_to_occupied(const formats::Grid2D& grid, double max_distance) {
  const cv::Size size(grid.width, grid.height);
  cv::Mat not_occupied(size, CV_8U);
  bool any = false;
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      const bool occ = grid.at(x, y) == formats::Cell::kOccupied;
      not_occupied.at<std::uint8_t>(y, x) = occ ? 0 : 255;
      any = any || occ;
    }
  }
  std::vector<float> out(grid.cells.size(), float(max_distance));
  if (!any) return out;
  cv::Mat dist;
  cv::distanceTransform(not_occupied, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      out[std::size_t(y) * grid.width + x] =
          float(std::min(max_distance, double(dist.at<float>(y, x)) * grid.resolution));
    }
  }
  return out;
}

double log_gaussian(double d, double sigma) {
  return -0.5 * (d * d) / (sigma * sigma) - std::log(sigma * std::sqrt(2.0 * M_PI));
}

LaserModelConfig em_laser_config(LaserModelConfig base, double map_resolution) {
  base.beams = 180;
  base.sigma_hit = std::max(0.05, map_resolution);
  base.likelihood_scale = 1.0;
  return base;
}

}  // namespace texgrid::localize
