#include "localize/core/kld.hpp"

#include <cmath>
#include <stdexcept>

#include "formats/voxel_key.hpp"

namespace texgrid::localize {

double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("normal_quantile: p must be in (0, 1)");
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                 1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01, -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  constexpr double p_low = 0.02425;
  if (p < p_low || p > 1.0 - p_low) {
    const double q = std::sqrt(-2.0 * std::log(p < p_low ? p : 1.0 - p));
    const double z = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
                     ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    return p < p_low ? z : -z;
  }
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

double kld_bound(std::size_t k, double epsilon, double delta) {
  if (k <= 1) return 1.0;
  const double km1 = double(k - 1);
  const double a = 2.0 / (9.0 * km1);
  const double z = normal_quantile(1.0 - delta);
  const double t = 1.0 - a + std::sqrt(a) * z;
  return km1 / (2.0 * epsilon) * t * t * t;
}

bool KldHistogram::add(const formats::Pose2& pose) {
  // 21 bits per axis: plenty for any building at 0.5 m bins.
  using formats::voxel_coordinate;
  return bins_.insert(formats::pack_voxel_key(voxel_coordinate(pose.yaw, config_.bin_yaw), voxel_coordinate(pose.y, config_.bin_xy),
                                              voxel_coordinate(pose.x, config_.bin_xy)))
      .second;
}

}  // namespace texgrid::localize
