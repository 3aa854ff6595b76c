#pragma once
// Motion models p(x_t | x_{t-1}, a_t): given an odometry increment, draw where a particle went.
// The increment `delta` is the odometry pose at t expressed in the odometry pose at t-1
// (formats::between(odom_t, odom_t-1)), so it is independent of the odometry frame.
#include <random>

#include "formats/pose.hpp"

namespace texgrid::localize {

class MotionModel {
 public:
  virtual ~MotionModel() = default;
  /// A sample of the pose reached from `pose` after the reported increment `delta`.
  virtual formats::Pose2 sample(const formats::Pose2& pose, const formats::Pose2& delta,
                                std::mt19937_64& rng) const = 0;
  /// log p(to | from, delta): the density sample() draws from, in the model's noise coordinates
  /// (up to a constant the smoother's backward weights do not need). Variances are floored at
  /// (0.1 mm)^2, so a step without motion is a sharp peak, not a delta.
  virtual double log_density(const formats::Pose2& from, const formats::Pose2& to,
                             const formats::Pose2& delta) const = 0;
};

/// Eliazar & Parr (ICML 2004), design.md: three independent Gaussians -- along the motion (D'),
/// across it (C) and the turn (T') -- whose means and variances are linear in the reported
/// translation D and turn T. Means: D' = D + mu_dd*D + mu_dt*T (likewise C, T'); variances
/// D^2*sigma_xd^2 + T^2*sigma_xt^2. Defaults are deliberately wide ("good coverage", section V-A).
struct EliazarParrConfig {
  double mu_dd = 0.0, mu_dt = 0.0;        ///< bias of the travelled distance [m/m], [m/rad]
  double mu_cd = 0.0, mu_ct = 0.0;        ///< bias of the lateral drift [m/m], [m/rad]
  double mu_td = 0.0, mu_tt = 0.0;        ///< bias of the turn [rad/m], [rad/rad]
  double sigma_dd = 0.10, sigma_dt = 0.02;  ///< std of D' per metre [m/m], per radian [m/rad]
  double sigma_cd = 0.05, sigma_ct = 0.02;  ///< std of C per metre [m/m], per radian [m/rad]
  double sigma_td = 0.05, sigma_tt = 0.10;  ///< std of T' per metre [rad/m], per radian [rad/rad]
};

class EliazarParrMotionModel final : public MotionModel {
 public:
  explicit EliazarParrMotionModel(EliazarParrConfig config = {}) : config_(config) {}
  formats::Pose2 sample(const formats::Pose2& pose, const formats::Pose2& delta,
                        std::mt19937_64& rng) const override;
  double log_density(const formats::Pose2& from, const formats::Pose2& to,
                     const formats::Pose2& delta) const override;

 private:
  EliazarParrConfig config_;
};

/// The standard odometry model (Thrun, Burgard, Fox, Probabilistic Robotics table 5.6):
/// rot1, trans, rot2, each perturbed by zero-mean noise of variance
/// var(rot1) = a1*rot1^2 + a2*trans^2, var(trans) = a3*trans^2 + a4*(rot1^2 + rot2^2),
/// var(rot2) = a1*rot2^2 + a2*trans^2.
struct OdometryModelConfig {
  double alpha1 = 0.02;  ///< rotation noise from rotation [rad^2/rad^2]
  double alpha2 = 0.02;  ///< rotation noise from translation [rad^2/m^2]
  double alpha3 = 0.02;  ///< translation noise from translation [m^2/m^2]
  double alpha4 = 0.01;  ///< translation noise from rotation [m^2/rad^2]
};

class OdometryMotionModel final : public MotionModel {
 public:
  explicit OdometryMotionModel(OdometryModelConfig config = {}) : config_(config) {}
  formats::Pose2 sample(const formats::Pose2& pose, const formats::Pose2& delta,
                        std::mt19937_64& rng) const override;
  /// In (rot1, trans, rot2), without the Jacobian 1/trans of the change to (x, y, yaw).
  double log_density(const formats::Pose2& from, const formats::Pose2& to,
                     const formats::Pose2& delta) const override;

 private:
  OdometryModelConfig config_;
};

}  // namespace texgrid::localize
