#include "localize/eval/run_quality.hpp"

#include <algorithm>
#include <limits>

namespace texgrid::localize {

ScanFitter::ScanFitter(const formats::Grid2D& map, const LaserModelConfig& laser, double fit_sigmas)
    : map_(&map), laser_(laser), distance_(distance_to_occupied(map, laser.max_distance)),
      fit_distance_(fit_sigmas * laser.sigma_hit) {
  laser_.beams = std::numeric_limits<std::size_t>::max();
}

ScanFit ScanFitter::fit(const formats::LaserScan& scan, const formats::Pose2& robot_pose) const {
  const BeamSet beams = select_beams(scan, laser_);
  ScanFit out;
  double sum = 0.0;
  std::size_t inside = 0;
  const double c = std::cos(robot_pose.yaw), s = std::sin(robot_pose.yaw);
  for (std::size_t k = 0; k < beams.end_x.size(); ++k) {
    const double x = robot_pose.x + c * beams.end_x[k] - s * beams.end_y[k];
    const double y = robot_pose.y + s * beams.end_x[k] + c * beams.end_y[k];
    const auto cell = map_->world_to_cell({x, y});
    const double d = map_->in_bounds(cell.x(), cell.y())
                         ? double(distance_[std::size_t(cell.y()) * map_->width + cell.x()])
                         : laser_.max_distance;
    sum += d;
    inside += d <= fit_distance_ ? 1 : 0;
  }
  out.endpoints = beams.end_x.size();
  if (out.endpoints > 0) out.fraction = double(inside) / double(out.endpoints), out.mean_distance = sum / double(out.endpoints);
  return out;
}

OdometryAgreement odometry_agreement(const formats::Pose2& odometry_before, const formats::Pose2& odometry_after,
                                     const formats::Pose2& estimate_before, const formats::Pose2& estimate_after,
                                     const RunQualityConfig& config) {
  const auto odo = formats::between(odometry_after, odometry_before);
  const auto est = formats::between(estimate_after, estimate_before);
  OdometryAgreement out;
  out.translation = std::hypot(est.x - odo.x, est.y - odo.y);
  out.rotation = std::abs(formats::wrap_angle(est.yaw - odo.yaw));
  out.jump = out.translation > config.jump_translation || out.rotation > config.jump_rotation;
  return out;
}

std::optional<std::size_t> first_index_staying_above(std::span<const double> values, double threshold) {
  std::size_t k = values.size();
  while (k > 0 && values[k - 1] >= threshold) --k;
  if (k == values.size()) return std::nullopt;
  return k;
}

RunQuality assess_run(const LocalizationResult& run, const formats::RobotLog& log, const ScanFitter* fitter,
                      const RunQualityConfig& config) {
  RunQuality q;
  std::vector<double> near;
  for (std::size_t k = 1; k < run.steps.size(); ++k) {
    const auto& step = run.steps[k];
    const auto& before = run.steps[k - 1];
    UpdateQuality u;
    u.t = step.t;
    u.spread = step.spread;
    if (fitter != nullptr && step.scan_index < log.scans.size()) {
      u.fit = fitter->fit(log.scans[step.scan_index], step.mean);
      ++q.scans_fitted;
      q.mean_fit += u.fit->fraction, q.mean_fit_distance += u.fit->mean_distance;
    }
    u.odometry = odometry_agreement(before.odometry, step.odometry, before.mean, step.mean, config);
    if (u.odometry.jump) q.jumps.push_back(k);
    near.push_back(u.spread.weight_near);
    q.updates.push_back(u);
  }
  if (q.scans_fitted > 0) q.mean_fit /= double(q.scans_fitted), q.mean_fit_distance /= double(q.scans_fitted);
  if (auto first = first_index_staying_above(near, config.converged_weight)) {
    if (!q.jumps.empty()) first = std::max(*first, q.jumps.back() - 1);  // the jump may be the snap onto the pose
    q.converged_update = *first + 1;
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t k = *first; k < q.updates.size(); ++k)
      if (q.updates[k].fit) sum += q.updates[k].fit->fraction, ++n;
    if (n > 0) q.mean_fit_converged = sum / double(n);
  }
  return q;
}

}  // namespace texgrid::localize
