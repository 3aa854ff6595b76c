#include "localize/core/particle_spread.hpp"

#include <algorithm>
#include <cmath>

namespace texgrid::localize {

ParticleSpread particle_spread(std::span<const formats::Pose2> poses, std::span<const double> weights,
                               const formats::Pose2& center, double radius, double heading) {
  ParticleSpread out;
  const std::size_t n = std::min(poses.size(), weights.size());
  double total = 0.0, squared = 0.0, c = 0.0, s = 0.0, near = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = weights[i];
    if (!(w > 0.0)) continue;
    const double dx = poses[i].x - center.x, dy = poses[i].y - center.y;
    const double d2 = dx * dx + dy * dy;
    total += w, squared += w * d2;
    c += w * std::cos(poses[i].yaw), s += w * std::sin(poses[i].yaw);
    if (d2 <= radius * radius && std::abs(formats::wrap_angle(poses[i].yaw - center.yaw)) <= heading) near += w;
  }
  if (!(total > 0.0)) return out;
  out.xy = std::sqrt(squared / total);
  // Mean resultant length R of the unit heading vectors (directional statistics).
  const double r = std::min(1.0, std::hypot(c, s) / total);
  out.yaw = r > 0.0 ? std::sqrt(-2.0 * std::log(r)) : M_PI;
  out.weight_near = near / total;
  return out;
}

}  // namespace texgrid::localize
