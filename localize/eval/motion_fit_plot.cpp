#include "localize/eval/motion_fit_plot.hpp"

#include <fmt/format.h>

#include <cmath>

#include "localize/eval/charts.hpp"

namespace texgrid::localize {

cv::Mat plot_motion_residuals(const MotionFit& fit) {
  constexpr double kHalfRange = 5.0, kBin = 0.25;  // standardized units
  const int bins = int(2.0 * kHalfRange / kBin);
  cv::Mat image;
  for (const auto& term : fit.residuals) {
    ChartSeries histogram{fmt::format("{} residuals / fitted std ({} steps)", term.name, term.standardized.size()),
                          {}, {}, {}, {200, 90, 0}, true};
    std::vector<double> counts(bins, 0.0);
    std::size_t outside = 0;
    for (double z : term.standardized) {
      const int b = int(std::floor((z + kHalfRange) / kBin));
      if (b < 0 || b >= bins) ++outside;
      else counts[b] += 1.0;
    }
    const double n = std::max<double>(1.0, double(term.standardized.size()));
    for (int b = 0; b < bins; ++b) {
      histogram.x.push_back(-kHalfRange + (b + 0.5) * kBin);
      histogram.y.push_back(counts[b] / (n * kBin));
    }
    ChartSeries normal{"fitted: N(0, 1)", {}, {}, {}, {0, 0, 200}};
    for (double z = -kHalfRange; z <= kHalfRange + 1e-9; z += 0.05) {
      normal.x.push_back(z);
      normal.y.push_back(std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI));
    }
    ChartConfig config;
    config.title = fmt::format("{} model, {} term: {} beyond +-{} std", fit.model, term.name, outside, kHalfRange);
    config.x_label = "standardized residual";
    config.y_label = "density";
    config.height = 300;
    const cv::Mat chart = plot_chart({histogram, normal}, config);
    if (image.empty()) image = chart;
    else cv::vconcat(image, chart, image);
  }
  return image;
}

}  // namespace texgrid::localize
