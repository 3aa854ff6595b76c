#pragma once
// The monocular camera sensor model of the seed paper (section V-B) over a textured voxel map:
// each particle's view rendered with Embree at scoring resolution, compared with the downsampled
// camera image (image_score.hpp), with delayed resampling when too many views miss texture.
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <span>
#include <vector>

#include "formats/camera_config.hpp"
#include "localize/camera/image_score.hpp"
#include "localize/core/sensor_model.hpp"
#include "pipeline/grid/frozen_grid.hpp"
#include "render/voxel_render.hpp"
#include "render/voxel_scene.hpp"

namespace texgrid::localize {

struct CameraModelConfig {
  CameraScoreConfig score;
  std::optional<formats::CameraConfig> camera;  ///< default: the log's camera.yaml, else built-in defaults
  std::optional<render::Pinhole> intrinsics;    ///< full-size intrinsics; default: from the camera config
  float max_range_m = 30.0f;                    ///< [m] rays end here (missing occupancy beyond)
  double max_image_dt_s = 0.25;                 ///< [s] an observation uses the log's nearest frame within this
  /// Global localization: uniform draws per particle that the first update weighs, resampled to
  /// the particle count (SensorModel::global_candidates; the laser models' 40). A view matches
  /// only within a few degrees of yaw and a fraction of a metre, so a building needs many draws
  /// to put any near the truth (docs/experiments.md, "Camera score: temperature and gaps").
  /// Costs one 40x update.
  std::size_t global_candidates = 40;
  /// Tracking: draws per particle around the start pose that the first image weighs before the
  /// first update (SensorModel::tracking_candidates), so that the best lineage starts from a pose
  /// the image supports, not from wherever the start spread put it (10 costs one 10x weighing).
  /// 1 (off) by default: it pays with motion spreads calibrated to the robot (calibrate-motion),
  /// not with the default spreads, under which the start's precision is gone within a few updates
  /// (docs/experiments.md, "The best lineage's start").
  std::size_t tracking_candidates = 1;
  /// Where a frame's image comes from (simulated runs held in memory); default: frame.file read
  /// from the log's folder.
  std::function<cv::Mat(const formats::CameraFrame&, const formats::RobotLog*)> images;
};

/// The FrozenGrid as render/'s plain scene input (keys, mean colors, observed faces, free keys).
render::VoxelSceneInput scene_input(const pipeline::FrozenGrid& grid);

/// The scene of a built map: load_map(mapdir), converted and meshed. Errors name the folder.
Result<render::VoxelScene> load_voxel_scene(const std::filesystem::path& mapdir);

/// Everything one weighing computed, for tests, plots and the benchmark.
struct CameraWeighing {
  std::vector<ParticleScore> scores;
  BatchWeighing batch;
  double sigma2 = 0.0;  ///< the temperature the weights used (0 when resampling was delayed)
};

class CameraSensorModel final : public SensorModel {
 public:
  explicit CameraSensorModel(render::VoxelScene scene, CameraModelConfig config = {});

  /// Per-pose scores without the set-wide decision (the filter uses weigh_all).
  void log_likelihood(const Observation& z, std::span<const formats::Pose2> poses,
                      std::span<double> out) const override;
  bool accepts(const Observation& z) const override;
  double terms(const Observation& z) const override;
  std::size_t global_candidates() const override { return config_.global_candidates; }
  std::size_t tracking_candidates() const override { return config_.tracking_candidates; }
  std::optional<BatchWeighing> weigh_all(const Observation& z, std::span<const formats::Pose2> poses,
                                         std::span<double> out) const override;
  /// weigh_all with its per-pose scores and the temperature the weights used (the run's, with
  /// Temperature::kRunEffectiveSampleSize): what a diagnosis reads l^2 back from.
  CameraWeighing weigh_all_scored(const Observation& z, std::span<const formats::Pose2> poses,
                                  std::span<double> out) const;

  /// Weighs camera poses against a normalized scoring image (scoring_image): renders all in
  /// parallel (TBB), decides delayed resampling, then inpaints and scores in parallel.
  CameraWeighing weigh_camera_poses(const cv::Mat& camera_normalized, const render::Pinhole& scoring_camera,
                                    std::span<const formats::Pose3> T_world_camera, std::span<double> out) const;
  /// The scoring-size pinhole of a camera (config.intrinsics, else the camera config's).
  render::Pinhole scoring_camera(const formats::CameraConfig& camera) const;
  /// The render from one camera pose.
  render::VoxelView render_view(const formats::Pose3& T_world_camera, const render::Pinhole& camera) const;
  /// The camera pose of a robot pose for the camera of z (camera.yaml mounting).
  formats::Pose3 camera_pose(const formats::Pose2& robot, const formats::CameraConfig& camera) const;
  formats::CameraConfig camera_for(const Observation& z) const;
  /// The camera frame of z: z.camera, else the log's frame nearest to z.t within max_image_dt_s.
  const formats::CameraFrame* frame_for(const Observation& z) const;
  /// The frame's image (BGR, full size) read from the log's folder; empty when unreadable.
  cv::Mat camera_image(const Observation& z) const;
  const render::VoxelScene& scene() const { return scene_; }
  const CameraModelConfig& config() const { return config_; }

 private:
  /// The normalized scoring image of z's frame, cached for the last frame.
  cv::Mat scoring_image_for(const Observation& z) const;
  /// The temperature of an update at z whose set gave `set_sigma2` (update_sigma2): with
  /// kRunEffectiveSampleSize the median over the run's updates so far, this one included (a run
  /// starts again when z's log changes or its time goes back).
  double run_sigma2(const Observation& z, double set_sigma2) const;

  render::VoxelScene scene_;
  CameraModelConfig config_;
  mutable std::mutex cache_mutex_;
  mutable const formats::CameraFrame* cached_frame_ = nullptr;
  mutable cv::Mat cached_image_;
  mutable std::mutex run_mutex_;
  mutable const formats::RobotLog* run_log_ = nullptr;
  mutable double run_last_t_ = 0.0;
  mutable std::vector<double> run_sigma2s_;
};

}  // namespace texgrid::localize
