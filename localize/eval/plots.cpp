#include "localize/eval/plots.hpp"

#include <fmt/format.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "formats/atomic_file.hpp"

namespace texgrid::localize {
namespace {

cv::Point to_pixel(const formats::Grid2D& g, int scale, double x, double y) {
  const double px = (x - g.origin.x()) / g.resolution * scale;
  const double py = (g.height - (y - g.origin.y()) / g.resolution) * scale;
  return {int(std::lround(px)), int(std::lround(py))};
}

void draw_pose(cv::Mat& image, const formats::Grid2D& g, int scale, const formats::Pose2& p, const cv::Scalar& color) {
  const auto c = to_pixel(g, scale, p.x, p.y);
  cv::circle(image, c, 8, color, 2, cv::LINE_AA);
  cv::line(image, c, to_pixel(g, scale, p.x + 0.5 * std::cos(p.yaw), p.y + 0.5 * std::sin(p.yaw)), color, 2, cv::LINE_AA);
}

}  // namespace

int plot_scale(const formats::Grid2D& grid, int min_pixels) {
  const int side = std::max({grid.width, grid.height, 1});
  return std::clamp((min_pixels + side - 1) / side, 1, 16);
}

cv::Mat render_map(const formats::Grid2D& g, int scale) {
  cv::Mat gray(g.height, g.width, CV_8U);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const auto c = g.at(x, y);
      gray.at<std::uint8_t>(g.height - 1 - y, x) =
          c == formats::Cell::kFree ? 254 : (c == formats::Cell::kOccupied ? 0 : 205);
    }
  }
  cv::Mat bgr;
  cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
  if (scale > 1) cv::resize(bgr, bgr, cv::Size(), scale, scale, cv::INTER_NEAREST);
  return bgr;
}

cv::Mat plot_trajectories(const formats::Grid2D& grid, const std::vector<PlotPath>& paths) {
  const int scale = plot_scale(grid);
  cv::Mat image = render_map(grid, scale);
  int legend_y = 20;
  for (const auto& path : paths) {
    if (path.trajectory == nullptr || path.trajectory->empty()) continue;
    std::vector<cv::Point> points;
    for (const auto& p : *path.trajectory) {
      points.push_back(to_pixel(grid, scale, p.pose.translation().x(), p.pose.translation().y()));
    }
    cv::polylines(image, points, false, path.color, 2, cv::LINE_AA);
    cv::circle(image, points.front(), 4, path.color, cv::FILLED, cv::LINE_AA);
    cv::putText(image, path.label, {10, legend_y}, cv::FONT_HERSHEY_SIMPLEX, 0.5, path.color, 1, cv::LINE_AA);
    legend_y += 18;
  }
  return image;
}

cv::Mat plot_particles(const formats::Grid2D& grid, const std::vector<formats::Pose2>& poses,
                       const std::vector<double>& weights, const formats::Pose2* truth, const std::string& title,
                       const formats::Pose2* estimate) {
  const int scale = plot_scale(grid);
  cv::Mat image = render_map(grid, scale);
  const double w_max = weights.empty() ? 1.0 : *std::max_element(weights.begin(), weights.end());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double f = w_max > 0 && i < weights.size() ? std::sqrt(weights[i] / w_max) : 1.0;
    const cv::Scalar color(40, 40, 120 + 135 * f);  // dark to bright red
    cv::circle(image, to_pixel(grid, scale, poses[i].x, poses[i].y), 2, color, cv::FILLED);
  }
  if (estimate != nullptr) draw_pose(image, grid, scale, *estimate, cv::Scalar(255, 90, 0));
  if (truth != nullptr) draw_pose(image, grid, scale, *truth, cv::Scalar(0, 160, 0));
  cv::putText(image, title, {10, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return image;
}

Status write_png(const std::filesystem::path& path, const cv::Mat& image) {
  return formats::write_path_atomic(path, [&](const std::filesystem::path& temp) -> Status {
    if (!cv::imwrite(temp.string(), image)) return BadInput(fmt::format("{}: cannot write the PNG", path.string()));
    return {};
  });
}

}  // namespace texgrid::localize
