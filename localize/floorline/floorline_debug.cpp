#include "localize/floorline/floorline_debug.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace texgrid::localize {

cv::Mat draw_rays(const FloorlineResult& result) {
  cv::Mat gray = result.images.dilated / 2 + 40;  // boundary light gray on dark gray
  cv::Mat out;
  cv::cvtColor(gray, out, cv::COLOR_GRAY2BGR);
  for (const auto& ray : result.rays) {
    const cv::Scalar color = ray.hit ? cv::Scalar(0, 200, 0) : cv::Scalar(200, 80, 0);
    cv::line(out, result.ray_origin, ray.end, color, 1, cv::LINE_AA);
    if (ray.hit) cv::circle(out, *ray.hit, 2, cv::Scalar(0, 0, 255), cv::FILLED);
  }
  return out;
}

namespace {

// Robot frame (x forward, y left) -> plot pixel (robot at the bottom middle, x up).
cv::Point to_plot(const Eigen::Vector2d& xy, const TopDownStyle& style) {
  const double px_per_m = style.size_px / (1.1 * style.extent_m);
  const double u = 0.5 * style.size_px - xy.y() * px_per_m;
  const double v = style.size_px - 0.05 * style.size_px - xy.x() * px_per_m;
  return {static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v))};
}

void draw_grid(cv::Mat& out, const TopDownStyle& style) {
  const int n = static_cast<int>(std::ceil(style.extent_m));
  for (int i = -n; i <= n; ++i) {
    const cv::Scalar color = i == 0 ? cv::Scalar(160, 160, 160) : cv::Scalar(225, 225, 225);
    cv::line(out, to_plot({0.0, i}, style), to_plot({2.0 * n, i}, style), color);  // lines of constant y
    if (i >= 0) cv::line(out, to_plot({i, -n}, style), to_plot({i, n}, style), color);  // constant x
  }
  const cv::Point robot = to_plot({0.0, 0.0}, style);
  cv::circle(out, robot, 6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::line(out, robot, to_plot({0.25, 0.0}, style), cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
}

}  // namespace

cv::Mat draw_scan_top_down(const std::vector<FloorlineReading>& scan, const std::vector<Eigen::Vector2d>& laser_xy,
                           const TopDownStyle& style) {
  cv::Mat out(style.size_px, style.size_px, CV_8UC3, cv::Scalar(255, 255, 255));
  draw_grid(out, style);
  cv::putText(out, "+ floorline (1-sigma range bar)   . laser   grid 1 m", {8, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  for (const auto& p : laser_xy) cv::circle(out, to_plot(p, style), 2, cv::Scalar(0, 0, 0), cv::FILLED);
  for (const auto& r : scan) {
    const Eigen::Vector2d dir(std::cos(r.bearing_rad), std::sin(r.bearing_rad));
    cv::line(out, to_plot(dir * (r.range_m - r.sigma_range_m), style),
             to_plot(dir * (r.range_m + r.sigma_range_m), style), cv::Scalar(230, 160, 120), 1, cv::LINE_AA);
    cv::drawMarker(out, to_plot(dir * r.range_m, style), cv::Scalar(200, 60, 0), cv::MARKER_CROSS, 8, 1);
  }
  return out;
}

std::vector<Eigen::Vector2d> laser_points_in_robot_frame(const formats::LaserScan& scan) {
  const formats::Pose2 laser_in_robot = formats::between(scan.laser_pose, scan.robot_pose);
  std::vector<Eigen::Vector2d> points;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r <= 0.0 || (scan.max_range > 0.0 && r >= scan.max_range)) continue;
    const double b = scan.bearing(i);
    const formats::Pose2 p = formats::compose(laser_in_robot, {r * std::cos(b), r * std::sin(b), 0.0});
    points.emplace_back(p.x, p.y);
  }
  return points;
}

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}
}  // namespace

LaserAgreement compare_with_laser(const std::vector<FloorlineReading>& scan,
                                  const std::vector<Eigen::Vector2d>& laser_xy, double max_range_m,
                                  double max_bearing_gap_rad) {
  std::vector<double> abs_err, rel_err;
  for (const auto& r : scan) {
    if (r.range_m > max_range_m) continue;
    const Eigen::Vector2d* best = nullptr;
    double best_gap = max_bearing_gap_rad;
    for (const auto& p : laser_xy) {
      const double gap = std::abs(formats::wrap_angle(std::atan2(p.y(), p.x()) - r.bearing_rad));
      if (gap <= best_gap) {
        best_gap = gap;
        best = &p;
      }
    }
    if (best == nullptr) continue;
    const double laser_range = best->norm();
    abs_err.push_back(std::abs(r.range_m - laser_range));
    rel_err.push_back(abs_err.back() / laser_range);
  }
  LaserAgreement a;
  a.compared = static_cast<int>(abs_err.size());
  a.median_abs_error_m = median(abs_err);
  a.median_abs_relative_error = median(rel_err);
  a.relative_errors = std::move(rel_err);
  return a;
}

}  // namespace texgrid::localize
