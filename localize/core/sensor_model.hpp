#pragma once
// Sensor models p(y_t | x_t, M): the log-likelihood of one observation for a batch of poses.
// Laser models live here; camera and floorline models (localize/camera, localize/floorline)
// implement the same interface.
#include <cmath>
#include <cstddef>
#include <optional>
#include <span>

#include "formats/pose.hpp"
#include "formats/robot_log.hpp"

namespace texgrid::localize {

/// What the robot sensed at one time step; a model uses the parts it needs.
struct Observation {
  double t = 0.0;                                ///< [s]
  const formats::LaserScan* laser = nullptr;     ///< scan at t, if any
  const formats::CameraFrame* camera = nullptr;  ///< image at t, if any
  const formats::RobotLog* log = nullptr;        ///< the run (camera.yaml, log directory), if any
};

/// The observation's camera frame, else the log's image nearest to z.t within max_dt_s; nullptr if none.
inline const formats::CameraFrame* nearest_camera_frame(const Observation& z, double max_dt_s) {
  if (z.camera != nullptr) return z.camera;
  if (z.log == nullptr) return nullptr;
  const formats::CameraFrame* best = nullptr;
  double best_dt = max_dt_s;
  for (const auto& frame : z.log->images) {
    const double dt = std::abs(frame.t - z.t);
    if (dt <= best_dt) best = &frame, best_dt = dt;
  }
  return best;
}

/// What a model that weighs the whole particle set at once decided (SensorModel::weigh_all).
struct BatchWeighing {
  bool skip_resampling = false;  ///< delayed resampling: equal weights, no resampling this step
  std::size_t zero_weight = 0;   ///< particles given probability zero
};

class SensorModel {
 public:
  virtual ~SensorModel() = default;
  /// out[i] = log p(z | poses[i]) up to a constant shared by all poses (out.size() == poses.size()).
  /// Called concurrently from several threads on disjoint chunks: must not mutate shared state.
  virtual void log_likelihood(const Observation& z, std::span<const formats::Pose2> poses,
                              std::span<double> out) const = 0;
  /// Whether z holds what this model needs (a laser model skips steps without a scan).
  virtual bool accepts(const Observation& z) const = 0;
  /// Number of independent terms in z (beams, pixels); the augmented-MCL averages are taken per
  /// term so that they do not swing with the observation size.
  virtual double terms(const Observation& /*z*/) const { return 1.0; }
  /// Global localization: uniform draws per particle worth weighing at the first update (see
  /// ParticleFilter::init_uniform). Models whose views match only near the true pose ask for many
  /// (the laser's and the camera's: 40); the default is 1.
  virtual std::size_t global_candidates() const { return 1; }
  /// Tracking: draws per particle around the start pose that the observation at the start weighs
  /// before the first update (ParticleFilter::weigh_start); 1 (the default): the start set is
  /// the unweighted draw.
  virtual std::size_t tracking_candidates() const { return 1; }
  /// Global localization: whether the first updates may refine every particle by scan matching
  /// on this model (GlobalStartConfig; dozens of weighings per particle). Default: no.
  virtual bool refines_global_start() const { return false; }
  /// Weighs all particles at once (out as in log_likelihood). Models whose decision depends on the
  /// whole set (the camera model's delayed resampling) override this; the default returns nullopt
  /// and the filter calls log_likelihood in parallel chunks instead.
  virtual std::optional<BatchWeighing> weigh_all(const Observation& /*z*/, std::span<const formats::Pose2> /*poses*/,
                                                 std::span<double> /*out*/) const {
    return std::nullopt;
  }
};

}  // namespace texgrid::localize
