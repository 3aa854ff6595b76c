#include "localize/eval/charts.hpp"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace texgrid::localize {
namespace {

constexpr int kLeft = 70, kRight = 20, kTop = 36, kBottom = 52;
const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225);

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  /// A non-empty range even for no data or a single value.
  Range padded() const {
    Range r = *this;
    if (!(r.lo <= r.hi)) r = {0.0, 1.0};
    if (r.hi - r.lo < 1e-12) r.lo -= 0.5, r.hi += 0.5;
    return r;
  }
};

std::string tick_label(double v, double step) {
  const int decimals = std::clamp(int(std::ceil(-std::log10(step))), 0, 6);
  return fmt::format("{:.{}f}", std::abs(v) < step * 1e-6 ? 0.0 : v, decimals);
}

void put_text(cv::Mat& image, const std::string& text, cv::Point at, double scale = 0.45,
              const cv::Scalar& color = kInk) {
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, color, 1, cv::LINE_AA);
}

int text_width(const std::string& text, double scale = 0.45) {
  int baseline = 0;
  return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width;
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(target - 1, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  std::vector<double> ticks;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) ticks.push_back(v);
  return ticks;
}

cv::Mat plot_chart(const std::vector<ChartSeries>& series, const ChartConfig& config) {
  cv::Mat image(config.height, config.width, CV_8UC3, cv::Scalar(255, 255, 255));
  Range xr, yr;
  for (const auto& s : series)
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      xr.add(s.x[i]);
      const double e = i < s.y_error.size() ? s.y_error[i] : 0.0;
      yr.add(s.y[i] + e);
      yr.add(s.y[i] - e);
    }
  if (config.y_from_zero) yr.add(0.0);
  xr = xr.padded();
  yr = yr.padded();
  // Headroom for the legend above the data, then round the axes out to ticks.
  int legend_rows = 0;
  for (const auto& s : series) legend_rows += !s.x.empty() && !s.y.empty();
  const double plot_h = config.height - kTop - kBottom, legend_h = 18.0 * legend_rows + 16.0;
  const double headroom = legend_rows > 0 && plot_h > 2 * legend_h ? legend_h / (plot_h - legend_h) : 0.05;
  const auto yt = nice_ticks(yr.lo, yr.hi + headroom * (yr.hi - yr.lo));
  const double step_y = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  yr.lo = std::min(yr.lo, yt.front());
  yr.hi = std::max(yr.hi, yt.back());
  const auto xt = nice_ticks(xr.lo, xr.hi, 8);
  const double x_pad = 0.03 * (xr.hi - xr.lo);  // end points off the frame
  xr.lo -= x_pad, xr.hi += x_pad;
  const double step_x = xt.size() > 1 ? xt[1] - xt[0] : 1.0;

  const cv::Rect plot(kLeft, kTop, config.width - kLeft - kRight, config.height - kTop - kBottom);
  auto px = [&](double x) { return plot.x + int(std::lround((x - xr.lo) / (xr.hi - xr.lo) * plot.width)); };
  auto py = [&](double y) { return plot.y + plot.height - int(std::lround((y - yr.lo) / (yr.hi - yr.lo) * plot.height)); };

  for (const double t : yt) {
    cv::line(image, {plot.x, py(t)}, {plot.x + plot.width, py(t)}, kGrid, 1);
    const std::string label = tick_label(t, step_y);
    put_text(image, label, {plot.x - 8 - text_width(label), py(t) + 5});
  }
  for (const double t : xt) {
    if (px(t) < plot.x || px(t) > plot.x + plot.width) continue;
    cv::line(image, {px(t), plot.y}, {px(t), plot.y + plot.height}, kGrid, 1);
    const std::string label = tick_label(t, step_x);
    put_text(image, label, {px(t) - text_width(label) / 2, plot.y + plot.height + 18});
  }
  cv::rectangle(image, plot, kInk, 1);
  put_text(image, config.title, {plot.x, 22}, 0.55);
  put_text(image, config.x_label, {plot.x + plot.width / 2 - text_width(config.x_label) / 2, config.height - 12});
  put_text(image, config.y_label, {6, plot.y - 8});

  // Legend in a white box at the top right, drawn after the data so that it stays readable.
  int legend_width = 0;
  for (const auto& s : series)
    if (!s.x.empty() && !s.y.empty()) legend_width = std::max(legend_width, text_width(s.label));
  const int legend_x = plot.x + plot.width - 10 - legend_width - 36;
  for (const auto& s : series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    if (n == 0) continue;
    std::vector<cv::Point> points;
    for (std::size_t i = 0; i < n; ++i) points.push_back({px(s.x[i]), py(s.y[i])});
    cv::polylines(image, points, false, s.color, 2, cv::LINE_AA);
    for (std::size_t i = 0; i < n; ++i) {
      if (s.markers) cv::circle(image, points[i], 4, s.color, cv::FILLED, cv::LINE_AA);
      if (i < s.y_error.size() && s.y_error[i] > 0.0) {
        const int top = py(s.y[i] + s.y_error[i]), bottom = py(s.y[i] - s.y_error[i]);
        cv::line(image, {points[i].x, top}, {points[i].x, bottom}, s.color, 1, cv::LINE_AA);
        cv::line(image, {points[i].x - 5, top}, {points[i].x + 5, top}, s.color, 1, cv::LINE_AA);
        cv::line(image, {points[i].x - 5, bottom}, {points[i].x + 5, bottom}, s.color, 1, cv::LINE_AA);
      }
    }
  }
  if (legend_rows > 0) {
    cv::rectangle(image, cv::Rect(legend_x - 6, plot.y + 4, legend_width + 42, 18 * legend_rows + 8),
                  cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(image, cv::Rect(legend_x - 6, plot.y + 4, legend_width + 42, 18 * legend_rows + 8), kGrid, 1);
  }
  int legend_y = plot.y + 20;
  for (const auto& s : series) {
    if (s.x.empty() || s.y.empty()) continue;
    cv::line(image, {legend_x, legend_y - 4}, {legend_x + 22, legend_y - 4}, s.color, 2, cv::LINE_AA);
    put_text(image, s.label, {legend_x + 28, legend_y});
    legend_y += 18;
  }
  return image;
}

}  // namespace texgrid::localize
