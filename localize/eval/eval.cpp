#include "localize/eval/eval.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "localize/core/localization_run.hpp"

namespace texgrid::localize {

Result<TrajectoryErrors> compare_trajectories(const formats::Trajectory& estimate,
                                              const formats::Trajectory& reference, const EvalConfig& config) {
  formats::Trajectory ref = reference;
  std::stable_sort(ref.begin(), ref.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  TrajectoryErrors e;
  double sum = 0.0, sum_sq = 0.0, sum_heading = 0.0;
  for (const auto& p : estimate) {
    const auto r = pose_at(ref, p.t, config.max_dt);
    if (!r) {
      ++e.unmatched;
      continue;
    }
    const auto est = formats::to_pose2(p.pose);
    const double xy = std::hypot(est.x - r->x, est.y - r->y);
    const double heading = std::abs(formats::wrap_angle(est.yaw - r->yaw)) * 180.0 / M_PI;
    ++e.matched;
    sum += xy, sum_sq += xy * xy, sum_heading += heading;
    e.max_xy = std::max(e.max_xy, xy);
    e.max_heading_deg = std::max(e.max_heading_deg, heading);
    e.final_xy = xy;
  }
  if (e.matched == 0) {
    return StageFailed(fmt::format("eval: no estimated pose has a reference pose within {} s ({} estimated, {} reference)",
                                   config.max_dt, estimate.size(), reference.size()));
  }
  e.mean_xy = sum / double(e.matched);
  e.ate_rmse = std::sqrt(sum_sq / double(e.matched));
  e.mean_heading_deg = sum_heading / double(e.matched);
  return e;
}

}  // namespace texgrid::localize
