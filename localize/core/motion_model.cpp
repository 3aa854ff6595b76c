#include "localize/core/motion_model.hpp"

#include <cmath>

namespace texgrid::localize {
namespace {

double gaussian(std::mt19937_64& rng, double mean, double variance) {
  if (variance <= 0.0) return mean;
  return std::normal_distribution<double>(mean, std::sqrt(variance))(rng);
}

}  // namespace

formats::Pose2 EliazarParrMotionModel::sample(const formats::Pose2& pose, const formats::Pose2& delta,
                                              std::mt19937_64& rng) const {
  const auto& c = config_;
  // The reported motion, decomposed as: turn T/2, move D along the heading and C across it, turn T/2.
  const double T = delta.yaw;
  const double ch = std::cos(T / 2.0), sh = std::sin(T / 2.0);
  const double D = ch * delta.x + sh * delta.y;
  const double C0 = -sh * delta.x + ch * delta.y;
  const double D2 = D * D, T2 = T * T;
  // Three independent Gaussian terms, mean and variance linear in D and T (design.md).
  const double d = gaussian(rng, D + c.mu_dd * D + c.mu_dt * T, D2 * c.sigma_dd * c.sigma_dd + T2 * c.sigma_dt * c.sigma_dt);
  const double lateral = gaussian(rng, C0 + c.mu_cd * D + c.mu_ct * T, D2 * c.sigma_cd * c.sigma_cd + T2 * c.sigma_ct * c.sigma_ct);
  const double turn = gaussian(rng, T + c.mu_td * D + c.mu_tt * T, D2 * c.sigma_td * c.sigma_td + T2 * c.sigma_tt * c.sigma_tt);
  const double heading = pose.yaw + turn / 2.0;
  const double hc = std::cos(heading), hs = std::sin(heading);
  return {pose.x + d * hc - lateral * hs, pose.y + d * hs + lateral * hc, formats::wrap_angle(pose.yaw + turn)};
}

formats::Pose2 OdometryMotionModel::sample(const formats::Pose2& pose, const formats::Pose2& delta,
                                           std::mt19937_64& rng) const {
  const auto& c = config_;
  const double trans = std::hypot(delta.x, delta.y);
  const double rot1 = trans < 1e-3 ? 0.0 : std::atan2(delta.y, delta.x);
  const double rot2 = formats::wrap_angle(delta.yaw - rot1);
  // Driving backwards is a small rotation, not a half turn (as ROS amcl's odometry model).
  const auto turn_size = [](double a) { return std::min(std::abs(a), std::abs(formats::wrap_angle(a + M_PI))); };
  const double r1 = turn_size(rot1), r2 = turn_size(rot2);
  const double rot1_hat = gaussian(rng, rot1, c.alpha1 * r1 * r1 + c.alpha2 * trans * trans);
  const double trans_hat = gaussian(rng, trans, c.alpha3 * trans * trans + c.alpha4 * (r1 * r1 + r2 * r2));
  const double rot2_hat = gaussian(rng, rot2, c.alpha1 * r2 * r2 + c.alpha2 * trans * trans);
  const double heading = pose.yaw + rot1_hat;
  return {pose.x + trans_hat * std::cos(heading), pose.y + trans_hat * std::sin(heading),
          formats::wrap_angle(pose.yaw + rot1_hat + rot2_hat)};
}

}  // namespace texgrid::localize
