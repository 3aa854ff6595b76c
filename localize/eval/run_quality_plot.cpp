#include "localize/eval/run_quality_plot.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "localize/eval/charts.hpp"

namespace texgrid::localize {

cv::Mat plot_run_quality(const RunQuality& q, double fit_distance) {
  ChartSeries fit{fmt::format("scan fit (end points within {:.2f} m of a wall)", fit_distance), {}, {}, {}, {0, 140, 0}};
  ChartSeries near{"weight near the mean (0.5 m, 10 deg)", {}, {}, {}, {200, 90, 0}};
  ChartSeries spread{"particle spread [m]", {}, {}, {}, {0, 60, 220}};
  ChartSeries distance{"mean end point distance to a wall [m]", {}, {}, {}, {0, 140, 0}};
  double spread_max = 0.0;
  for (std::size_t k = 0; k < q.updates.size(); ++k) {
    const auto& u = q.updates[k];
    const double x = double(k + 1);
    near.x.push_back(x), near.y.push_back(u.spread.weight_near);
    spread.x.push_back(x), spread.y.push_back(u.spread.xy);
    spread_max = std::max(spread_max, u.spread.xy);
    if (u.fit) {
      fit.x.push_back(x), fit.y.push_back(u.fit->fraction);
      distance.x.push_back(x), distance.y.push_back(u.fit->mean_distance);
      spread_max = std::max(spread_max, u.fit->mean_distance);
    }
  }
  std::vector<ChartSeries> top = {fit, near}, bottom = {spread, distance};
  if (q.converged_update) {  // a vertical line at the converged update
    const double x = double(*q.converged_update);
    const std::string label = fmt::format("converged (update {})", *q.converged_update);
    top.push_back({label, {x, x}, {0.0, 1.0}, {}, {120, 120, 120}});
    bottom.push_back({label, {x, x}, {0.0, std::max(spread_max, 0.1)}, {}, {120, 120, 120}});
  }
  ChartConfig config;
  config.title = q.converged_update ? fmt::format("Run quality: converged at update {}", *q.converged_update)
                                    : std::string("Run quality: not converged (to the end)");
  config.x_label = "update";
  config.y_label = "fraction";
  const cv::Mat upper = plot_chart(top, config);
  config.title = "Particle spread and scan distance";
  config.y_label = "m";
  const cv::Mat lower = plot_chart(bottom, config);
  cv::Mat image;
  cv::vconcat(upper, lower, image);
  return image;
}

}  // namespace texgrid::localize
