#include "localize/core/motion_model.hpp"

#include <algorithm>
#include <cmath>

namespace texgrid::localize {
namespace {

double gaussian(std::mt19937_64& rng, double mean, double variance) {
  if (variance <= 0.0) return mean;
  return std::normal_distribution<double>(mean, std::sqrt(variance))(rng);
}

constexpr double kMinVariance = 1e-8;  // (0.1 mm)^2, (0.1 mrad)^2

double log_normal(double residual, double variance) {
  variance = std::max(variance, kMinVariance);
  return -0.5 * (std::log(2.0 * M_PI * variance) + residual * residual / variance);
}

/// The Eliazar-Parr model's three Gaussian terms for a reported motion: the motion decomposed as
/// turn T/2, move D along the heading and C across it, turn T/2; each term's mean and variance
/// linear in D and T (design.md).
struct EliazarParrTerms {
  double mean_d, var_d, mean_c, var_c, mean_t, var_t;
};

EliazarParrTerms eliazar_parr_terms(const EliazarParrConfig& c, const formats::Pose2& delta) {
  const double T = delta.yaw;
  const double ch = std::cos(T / 2.0), sh = std::sin(T / 2.0);
  const double D = ch * delta.x + sh * delta.y;
  const double C0 = -sh * delta.x + ch * delta.y;
  const double D2 = D * D, T2 = T * T;
  return {D + c.mu_dd * D + c.mu_dt * T,  D2 * c.sigma_dd * c.sigma_dd + T2 * c.sigma_dt * c.sigma_dt,
          C0 + c.mu_cd * D + c.mu_ct * T, D2 * c.sigma_cd * c.sigma_cd + T2 * c.sigma_ct * c.sigma_ct,
          T + c.mu_td * D + c.mu_tt * T,  D2 * c.sigma_td * c.sigma_td + T2 * c.sigma_tt * c.sigma_tt};
}

/// The odometry model's reported motion as rot1, trans, rot2 (Thrun et al., Probabilistic Robotics
/// 5.4) and each term's variance; driving backwards is a small rotation, not a half turn (as ROS
/// amcl's odometry model).
struct OdometryTerms {
  double trans, rot1, rot2, var_rot1, var_trans, var_rot2;
};

OdometryTerms odometry_terms(const OdometryModelConfig& c, const formats::Pose2& delta) {
  const double trans = std::hypot(delta.x, delta.y);
  const double rot1 = trans < 1e-3 ? 0.0 : std::atan2(delta.y, delta.x);
  const double rot2 = formats::wrap_angle(delta.yaw - rot1);
  const auto turn_size = [](double a) { return std::min(std::abs(a), std::abs(formats::wrap_angle(a + M_PI))); };
  const double r1 = turn_size(rot1), r2 = turn_size(rot2);
  return {trans, rot1, rot2, c.alpha1 * r1 * r1 + c.alpha2 * trans * trans,
          c.alpha3 * trans * trans + c.alpha4 * (r1 * r1 + r2 * r2), c.alpha1 * r2 * r2 + c.alpha2 * trans * trans};
}

}  // namespace

double EliazarParrMotionModel::log_density(const formats::Pose2& from, const formats::Pose2& to,
                                           const formats::Pose2& delta) const {
  const auto g = eliazar_parr_terms(config_, delta);
  // The step taken, in the same decomposition: turn/2, (d, lateral), turn/2 (unit Jacobian).
  const auto step = formats::between(to, from);
  const double turn = step.yaw, hc = std::cos(turn / 2.0), hs = std::sin(turn / 2.0);
  const double d = hc * step.x + hs * step.y, lateral = -hs * step.x + hc * step.y;
  return log_normal(d - g.mean_d, g.var_d) + log_normal(lateral - g.mean_c, g.var_c) +
         log_normal(formats::wrap_angle(turn - g.mean_t), g.var_t);
}

double OdometryMotionModel::log_density(const formats::Pose2& from, const formats::Pose2& to,
                                        const formats::Pose2& delta) const {
  const auto g = odometry_terms(config_, delta);
  // The step taken as rot1, trans, rot2; a step against the reported direction is a negative trans.
  const auto step = formats::between(to, from);
  double trans_hat = std::hypot(step.x, step.y);
  double rot1_hat = trans_hat < 1e-9 ? g.rot1 : std::atan2(step.y, step.x);
  if (std::abs(formats::wrap_angle(rot1_hat - g.rot1)) > M_PI / 2.0) {
    trans_hat = -trans_hat;
    rot1_hat = formats::wrap_angle(rot1_hat + M_PI);
  }
  const double rot2_hat = formats::wrap_angle(step.yaw - rot1_hat);
  return log_normal(formats::wrap_angle(rot1_hat - g.rot1), g.var_rot1) + log_normal(trans_hat - g.trans, g.var_trans) +
         log_normal(formats::wrap_angle(rot2_hat - g.rot2), g.var_rot2);
}

formats::Pose2 EliazarParrMotionModel::sample(const formats::Pose2& pose, const formats::Pose2& delta,
                                              std::mt19937_64& rng) const {
  const auto g = eliazar_parr_terms(config_, delta);
  const double d = gaussian(rng, g.mean_d, g.var_d);
  const double lateral = gaussian(rng, g.mean_c, g.var_c);
  const double turn = gaussian(rng, g.mean_t, g.var_t);
  const double heading = pose.yaw + turn / 2.0;
  const double hc = std::cos(heading), hs = std::sin(heading);
  return {pose.x + d * hc - lateral * hs, pose.y + d * hs + lateral * hc, formats::wrap_angle(pose.yaw + turn)};
}

formats::Pose2 OdometryMotionModel::sample(const formats::Pose2& pose, const formats::Pose2& delta,
                                           std::mt19937_64& rng) const {
  const auto g = odometry_terms(config_, delta);
  const double rot1_hat = gaussian(rng, g.rot1, g.var_rot1);
  const double trans_hat = gaussian(rng, g.trans, g.var_trans);
  const double rot2_hat = gaussian(rng, g.rot2, g.var_rot2);
  const double heading = pose.yaw + rot1_hat;
  return {pose.x + trans_hat * std::cos(heading), pose.y + trans_hat * std::sin(heading),
          formats::wrap_angle(pose.yaw + rot1_hat + rot2_hat)};
}

}  // namespace texgrid::localize
