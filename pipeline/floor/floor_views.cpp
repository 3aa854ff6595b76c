#include "pipeline/floor/floor_views.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <string>

namespace texgrid::pipeline {
namespace {

constexpr int kBarWidth = 18;     // [px] the colour bar
constexpr int kLegendWidth = 110; // [px] the strip right of the map: bar and labels
const cv::Scalar kText(0, 0, 0);

/// Pixels per cell so that the map is about 640 px on its long side (1..8).
int cell_scale(const formats::Grid2D& frame) {
  return std::clamp(static_cast<int>(std::ceil(640.0 / std::max({frame.width, frame.height, 1}))), 1, 8);
}

/// A white canvas with room for the map (row 0 = largest y) and the legend strip.
cv::Mat canvas_for(const formats::Grid2D& frame, int scale) {
  const int rows = std::max(frame.height * scale, 240);
  return {rows, frame.width * scale + kLegendWidth, CV_8UC3, cv::Scalar(255, 255, 255)};
}

void fill_cell(cv::Mat& canvas, const formats::Grid2D& frame, int scale, int ix, int iy, const cv::Vec3b& bgr) {
  canvas(cv::Rect(ix * scale, (frame.height - 1 - iy) * scale, scale, scale)).setTo(cv::Scalar(bgr[0], bgr[1], bgr[2]));
}

/// A vertical colour bar right of the map: `color(t)` for t = 0 (bottom) .. 1 (top), labelled at
/// both ends and the middle, the title above it.
template <class ColorAt>
void draw_legend(cv::Mat& canvas, int map_cols, const std::string& title, const std::string& low, const std::string& mid,
                 const std::string& high, ColorAt&& color) {
  const int x = map_cols + 10, top = 30, bottom = std::min(canvas.rows - 20, top + 200);
  for (int y = top; y <= bottom; ++y) {
    const cv::Vec3b c = color(static_cast<double>(bottom - y) / (bottom - top));
    cv::line(canvas, {x, y}, {x + kBarWidth, y}, cv::Scalar(c[0], c[1], c[2]));
  }
  cv::rectangle(canvas, {x, top}, {x + kBarWidth, bottom}, kText);
  const auto label = [&](const std::string& text, int y) {
    cv::putText(canvas, text, {x + kBarWidth + 4, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.38, kText, 1, cv::LINE_AA);
  };
  label(high, top), label(mid, (top + bottom) / 2), label(low, bottom);
  cv::putText(canvas, title, {map_cols + 4, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kText, 1, cv::LINE_AA);
}

/// OpenCV's viridis colour map, looked up once (applyColorMap builds its table on every call).
cv::Vec3b viridis(double t) {
  static const cv::Mat table = [] {
    cv::Mat ramp(1, 256, CV_8UC1), bgr;
    for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
    cv::applyColorMap(ramp, bgr, cv::COLORMAP_VIRIDIS);
    return bgr;
  }();
  return table.at<cv::Vec3b>(0, static_cast<int>(std::lround(std::clamp(t, 0.0, 1.0) * 255.0)));
}

const cv::Vec3b kNoVoxel(150, 150, 150);
const cv::Vec3b kUnknownCell(235, 206, 170);  // light blue: never observed

}  // namespace

cv::Mat render_height_view(const formats::Grid2D& frame, const TopView& top, double floor_z) {
  double high = -std::numeric_limits<double>::infinity();
  for (const float z : top.top_z) {
    if (!std::isnan(z)) high = std::max(high, static_cast<double>(z));
  }
  const double low = std::isfinite(high) ? std::min(floor_z, high) : 0.0;
  const double span = std::isfinite(high) && high > low ? high - low : 1.0;
  const int scale = cell_scale(frame);
  cv::Mat canvas = canvas_for(frame, scale);
  for (int iy = 0; iy < frame.height; ++iy) {
    for (int ix = 0; ix < frame.width; ++ix) {
      const float z = top.top_z[static_cast<std::size_t>(iy) * frame.width + ix];
      fill_cell(canvas, frame, scale, ix, iy, std::isnan(z) ? kNoVoxel : viridis((z - low) / span));
    }
  }
  const auto metres = [](double z) { return fmt::format("{:.2f} m", z); };
  draw_legend(canvas, frame.width * scale, "top height", metres(low), metres(low + span / 2), metres(low + span), viridis);
  return canvas;
}

cv::Mat render_probability_view(const formats::Grid2D& grid) {
  const int scale = cell_scale(grid);
  cv::Mat canvas = canvas_for(grid, scale);
  const auto grey = [](double p) {
    const auto v = static_cast<std::uint8_t>(std::lround((1.0 - std::clamp(p, 0.0, 1.0)) * 255.0));
    return cv::Vec3b(v, v, v);
  };
  const bool has_p = grid.occupancy_probability.size() == grid.cells.size();
  for (int iy = 0; iy < grid.height; ++iy) {
    for (int ix = 0; ix < grid.width; ++ix) {
      const std::size_t c = static_cast<std::size_t>(iy) * grid.width + ix;
      const formats::Cell cell = grid.cells[c];
      cv::Vec3b bgr = kUnknownCell;
      if (cell != formats::Cell::kUnknown) {
        bgr = has_p ? grey(grid.occupancy_probability[c]) : grey(cell == formats::Cell::kOccupied ? 1.0 : 0.0);
      }
      fill_cell(canvas, grid, scale, ix, iy, bgr);
    }
  }
  draw_legend(canvas, grid.width * scale, "P(occupied)", "0 free", "0.5", "1 occupied", grey);
  return canvas;
}

}  // namespace texgrid::pipeline
