#include "experiments/camera_kidnapped.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <set>
#include <tuple>

namespace texgrid::bench {

namespace {

constexpr double kNearM = 0.5, kNearYaw = 15.0 * M_PI / 180.0, kFarM = 1.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// l^2 of one pose for the observation at t (infinite where it is not scored: zero weight), from
/// the render itself: no temperature involved.
double l2_at(const localize::CameraSensorModel& model, const formats::RobotLog& log, double t, const formats::Pose2& p) {
  const localize::Observation z{t, nullptr, nullptr, &log};
  const cv::Mat raw = model.camera_image(z);
  if (raw.empty()) return kInf;
  const cv::Mat image = localize::scoring_image(raw, model.config().score);
  const auto camera = model.camera_for(z);
  const auto view = model.render_view(model.camera_pose(p, camera), model.scoring_camera(camera));
  localize::ParticleScore s = localize::classify(view, model.config().score);
  localize::score(s, view, image, model.config().score);
  return s.scored ? s.l2_squared : kInf;
}

double yaw_error(const formats::Pose2& a, const formats::Pose2& b) { return std::abs(formats::wrap_angle(a.yaw - b.yaw)); }
double deg(double rad) { return rad * 180.0 / M_PI; }

/// How spread the set is: distinct 1 m x 1 m x 45 deg bins it occupies.
std::size_t occupied_bins(const std::vector<formats::Pose2>& poses) {
  std::set<std::tuple<int, int, int>> bins;
  for (const auto& p : poses)
    bins.emplace(int(std::floor(p.x)), int(std::floor(p.y)), int(std::floor((p.yaw + M_PI) / (M_PI / 4.0))));
  return bins.size();
}

}  // namespace

std::optional<localize::BatchWeighing> RecordingSensor::weigh_all(const localize::Observation& z,
                                                                  std::span<const formats::Pose2> poses,
                                                                  std::span<double> out) const {
  const localize::CameraWeighing w = model_.weigh_all_scored(z, poses, out);
  RecordedWeighing record{z.t, {poses.begin(), poses.end()}, {out.begin(), out.end()}, {}, w.sigma2, w.batch.skip_resampling};
  record.l2.reserve(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i)
    record.l2.push_back(i < w.scores.size() && w.scores[i].scored && !w.scores[i].zero_weight ? w.scores[i].l2_squared : kInf);
  weighings_.push_back(std::move(record));
  const std::optional<localize::BatchWeighing> batch = w.batch;
  if (exponent_ != 1.0)
    for (auto& v : out) v *= exponent_;
  return batch;
}

void print_kidnapped_diagnosis(const localize::CameraSensorModel& model, const formats::RobotLog& log,
                               const RecordingSensor& recorded, const localize::LocalizationResult& result) {
  fmt::print("  update | truth x, y [m], yaw [deg] | within 0.5 m / and 15 deg | l2: truth pose, best near, best > 1 m "
             "away (its pose) | particles scoring better than the truth pose | log-w gap near-far | sigma^2 | N_eff | w near truth (0.5 m; 1 m: this update's likelihood share) | 1 m x 45 deg bins\n");
  const auto& w = recorded.weighings();
  for (std::size_t k = 0; k < w.size(); ++k) {
    const auto truth = localize::pose_at(log.groundtruth, w[k].t, 0.05);
    if (!truth) continue;
    const double l2_truth = l2_at(model, log, w[k].t, *truth);
    std::size_t near_pos = 0, near = 0, better = 0;
    double best_near = kInf, best_far = kInf, max_ll = -kInf, sum = 0.0, within_1m = 0.0;
    for (const double v : w[k].log_lik) max_ll = std::max(max_ll, v);
    formats::Pose2 far_pose;
    for (std::size_t i = 0; i < w[k].poses.size(); ++i) {
      const auto& p = w[k].poses[i];
      const double d = std::hypot(p.x - truth->x, p.y - truth->y), l2 = w[k].l2[i];
      better += l2 < l2_truth ? 1 : 0;
      const double lik = std::isfinite(w[k].log_lik[i]) ? std::exp(recorded.exponent() * (w[k].log_lik[i] - max_ll)) : 0.0;
      sum += lik, within_1m += d <= 1.0 ? lik : 0.0;
      if (d <= kNearM) {
        ++near_pos;
        if (yaw_error(p, *truth) <= kNearYaw) ++near, best_near = std::min(best_near, l2);
      } else if (d > kFarM && l2 < best_far) {
        best_far = l2, far_pose = p;
      }
    }
    // In log-weight units of this update's temperature (0 when delayed: all weights equal).
    const double gap = w[k].sigma2 > 0.0 ? (best_far - best_near) / (2.0 * w[k].sigma2) : 0.0;
    const auto& s = k + 1 < result.steps.size() ? result.steps[k + 1] : result.steps.back();
    fmt::print("  {:>3} | {:5.2f} {:5.2f} {:5.0f} | {:>3} / {:>2} | {:6.0f} {:6.0f} {:6.0f} ({:5.2f} {:5.2f} {:5.0f}) | "
               "{:>4} of {} | {:+6.1f} | {:6.0f} | {:6.1f}{} | {:.3f} {:.3f} | {}\n",
               k + 1, truth->x, truth->y, deg(truth->yaw), near_pos, near, l2_truth, best_near, best_far, far_pose.x,
               far_pose.y, deg(far_pose.yaw), better, w[k].poses.size(), std::isfinite(gap) ? gap : 0.0,
               w[k].sigma2, s.stats.n_eff, s.stats.resampled ? " r" : "  ", s.weight_near_truth.value_or(0.0), sum > 0 ? within_1m / sum : 0.0, occupied_bins(w[k].poses));
  }
}

std::vector<double> likelihood_share_near_truth(const formats::RobotLog& log, const RecordingSensor& recorded,
                                               double radius) {
  std::vector<double> out;
  for (const auto& w : recorded.weighings()) {
    const auto truth = localize::pose_at(log.groundtruth, w.t, 0.05);
    double max_ll = -kInf, sum = 0.0, near = 0.0;
    for (const double v : w.log_lik) max_ll = std::max(max_ll, v);
    for (std::size_t i = 0; truth && i < w.poses.size(); ++i) {
      const double lik = std::isfinite(w.log_lik[i]) ? std::exp(recorded.exponent() * (w.log_lik[i] - max_ll)) : 0.0;
      sum += lik, near += std::hypot(w.poses[i].x - truth->x, w.poses[i].y - truth->y) <= radius ? lik : 0.0;
    }
    out.push_back(sum > 0.0 ? near / sum : 0.0);
  }
  return out;
}

void print_offset_sensitivity(const localize::CameraSensorModel& model, const formats::RobotLog& log,
                              const RecordingSensor& recorded, const std::vector<std::size_t>& updates) {
  const double yaws[] = {-30, -20, -15, -10, -5, -2, 0, 2, 5, 10, 15, 20, 30};
  const double along[] = {-3, -2, -1, -0.5, -0.25, 0.25, 0.5, 1, 2, 3};
  const double across[] = {-0.5, -0.25, 0.25, 0.5};
  for (const std::size_t k : updates) {
    if (k == 0 || k > recorded.weighings().size()) continue;
    const double t = recorded.weighings()[k - 1].t;
    const auto truth = localize::pose_at(log.groundtruth, t, 0.05);
    if (!truth) continue;
    fmt::print("  update {} at ({:.2f}, {:.2f}, {:.0f} deg): l2 vs yaw offset [deg]:", k, truth->x, truth->y, deg(truth->yaw));
    for (const double y : yaws)
      fmt::print(" {:+.0f}:{:.0f}", y, l2_at(model, log, t, {truth->x, truth->y, truth->yaw + y * M_PI / 180.0}));
    fmt::print("\n    along the heading [m]:");
    const double c = std::cos(truth->yaw), s = std::sin(truth->yaw);
    for (const double a : along) fmt::print(" {:+.2f}:{:.0f}", a, l2_at(model, log, t, {truth->x + a * c, truth->y + a * s, truth->yaw}));
    fmt::print(" | across [m]:");
    for (const double a : across) fmt::print(" {:+.2f}:{:.0f}", a, l2_at(model, log, t, {truth->x - a * s, truth->y + a * c, truth->yaw}));
    fmt::print("\n");
  }
}

}  // namespace texgrid::bench
