// Color agreement of an aligned pair (see color_agreement.hpp).
#include "pipeline/register/color_agreement.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "pipeline/register/cloud_metrics.hpp"

namespace texgrid::pipeline {
namespace {

double luminance(const formats::Rgb& c) { return 0.299 * c.r + 0.587 * c.g + 0.114 * c.b; }

}  // namespace

double color_disagreement(const formats::ColorCloud& target, const formats::ColorCloud& source,
                          const formats::Pose3& T_target_source, double radius_m, std::size_t stride) {
  if (!target.has_colors() || !source.has_colors()) return -1.0;
  const detail::NeighborGrid grid(target.points, radius_m);
  const Eigen::Isometry3f T = T_target_source.cast<float>();
  std::vector<double> ls, lt;
  for (std::size_t i = 0; i < source.size(); i += std::max<std::size_t>(stride, 1)) {
    const auto hit = grid.nearest_within(T * source.points[i], radius_m);
    if (!hit) continue;
    ls.push_back(luminance(source.colors[i]));
    lt.push_back(luminance(target.colors[hit->index]));
  }
  if (ls.size() < 20) return -1.0;
  double ms = 0.0, mt = 0.0;
  for (std::size_t k = 0; k < ls.size(); ++k) ms += ls[k], mt += lt[k];
  ms /= static_cast<double>(ls.size());
  mt /= static_cast<double>(lt.size());
  std::vector<double> d(ls.size());
  for (std::size_t k = 0; k < ls.size(); ++k) d[k] = std::abs((ls[k] - ms) - (lt[k] - mt));
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

}  // namespace texgrid::pipeline
