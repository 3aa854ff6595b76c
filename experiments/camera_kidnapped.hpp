#pragma once
// The kidnapped-robot run of camera_paper_bench taken apart (global-localization
// target): a sensor wrapper that records every weighing (poses and log-likelihoods), and per-update
// figures from it -- particles near the truth, their l^2 against the truth pose's own and the best
// wrong pose's, where the robot is -- plus the render score's sensitivity to yaw and position
// offsets at the true pose.
#include <vector>

#include "localize/camera/camera_sensor_model.hpp"
#include "localize/core/localization_run.hpp"

namespace texgrid::bench {

/// One weighing the filter asked for: the poses (after the motion step), their log-likelihoods,
/// their l^2 (infinite where a pose was not scored: zero weight, or resampling delayed) and the
/// temperature sigma^2 the weights used (the run's, when it comes from the data).
struct RecordedWeighing {
  double t = 0.0;  ///< [s]
  std::vector<formats::Pose2> poses;
  std::vector<double> log_lik;
  std::vector<double> l2;
  double sigma2 = 0.0;
  bool delayed = false;
};

/// Forwards to the camera model and records each weighing (const calls; not thread-shared). With
/// `exponent` b != 1 the filter gets b * log p (p^b: sigma^2 / b), the record keeps log p.
class RecordingSensor final : public localize::SensorModel {
 public:
  explicit RecordingSensor(const localize::CameraSensorModel& model, double exponent = 1.0)
      : model_(model), exponent_(exponent) {}
  void log_likelihood(const localize::Observation& z, std::span<const formats::Pose2> poses,
                      std::span<double> out) const override {
    model_.log_likelihood(z, poses, out);
  }
  bool accepts(const localize::Observation& z) const override { return model_.accepts(z); }
  double terms(const localize::Observation& z) const override { return model_.terms(z); }
  std::size_t global_candidates() const override { return model_.global_candidates(); }
  std::size_t tracking_candidates() const override { return model_.tracking_candidates(); }
  std::optional<localize::BatchWeighing> weigh_all(const localize::Observation& z, std::span<const formats::Pose2> poses,
                                                   std::span<double> out) const override;
  const std::vector<RecordedWeighing>& weighings() const { return weighings_; }
  double exponent() const { return exponent_; }

 private:
  const localize::CameraSensorModel& model_;
  double exponent_ = 1.0;
  mutable std::vector<RecordedWeighing> weighings_;
};

/// Per update: truth, particles within 0.5 m (and 15 deg) of it, l^2 of the truth pose, of the best
/// near particle and of the best particle > 1 m away (and where that one is), N_eff, weight near truth.
void print_kidnapped_diagnosis(const localize::CameraSensorModel& model, const formats::RobotLog& log,
                               const RecordingSensor& recorded, const localize::LocalizationResult& result);

/// Per update, the share of this update's likelihood (b * log p) within `radius` of the truth: the
/// filter's weight there when it resamples every update (the paper's loop; a delayed update's equal
/// weights give the share of particles).
std::vector<double> likelihood_share_near_truth(const formats::RobotLog& log, const RecordingSensor& recorded, double radius);

/// l^2 at the true pose of the given updates against yaw offsets and offsets along / across the heading.
void print_offset_sensitivity(const localize::CameraSensorModel& model, const formats::RobotLog& log,
                              const RecordingSensor& recorded, const std::vector<std::size_t>& updates);

}  // namespace texgrid::bench
