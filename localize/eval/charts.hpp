#pragma once
// Line charts drawn with OpenCV (no plotting library on Debian's C++ side): axes with round ticks,
// a legend, optional markers and error bars. Used for errors over time and the seed paper's Fig. 3.
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace texgrid::localize {

struct ChartSeries {
  std::string label;
  std::vector<double> x, y;
  std::vector<double> y_error;  ///< optional: +- this at each point (drawn as error bars)
  cv::Scalar color{0, 0, 0};    ///< BGR
  bool markers = false;         ///< a dot at each point
};

struct ChartConfig {
  std::string title;
  std::string x_label, y_label;
  int width = 800;              ///< [px]
  int height = 420;             ///< [px]
  bool y_from_zero = true;      ///< start the y axis at 0 (errors are non-negative)
};

/// A white BGR image with the series drawn over common axes. Series without points are skipped;
/// an empty chart still gets its axes and title.
cv::Mat plot_chart(const std::vector<ChartSeries>& series, const ChartConfig& config);

/// "Nice" tick positions (1, 2 or 5 x 10^k apart) covering [lo, hi] with about `target` ticks.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace texgrid::localize
