#pragma once
// The scenes experiments/camera_landscape_bench compares: the voxel map drawn with each variant
// of VoxelSceneInput's face depths, and sensor models that render the world's own mesh in place of
// the whole map (MeshCameraModel) or of one part of it (HybridModel).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>

#include <opencv2/core.hpp>

#include "localize/camera/camera_sensor_model.hpp"
#include "render/shading.hpp"
#include "render/triangle_scene.hpp"
#include "sim/robot_sim.hpp"

namespace texgrid::bench {

/// Where the map's faces are drawn (VoxelSceneInput's depths and switches).
struct SceneVariant {
  double single = 0.0;     ///< [voxels] surface_depth_voxels
  double twofold = 0.0;    ///< [voxels] double_layer_depth_voxels
  bool steps = false;      ///< surface_steps
  bool vertical = false;   ///< vertical_depths
  bool one_sided = true;   ///< one_sided_faces
  bool fitted = false;     ///< fitted_surfaces (the others: the cube path)
};

/// The variants side by side: before the landscape study; one-sided faces only; the default
/// (floor, ceiling and tops drawn inside their voxels); the simulated lab's best (patchworks and
/// vertical faces too: worse on the 4-station map of camera_sim_test); vertical depths only;
/// patchworks only; each voxel's fitted plane (fitted_surfaces).
std::span<const SceneVariant> scene_variants();

/// The grid's scene drawn as `variant` says.
render::VoxelScene build_scene(const pipeline::FrozenGrid& grid, const SceneVariant& variant);

/// d<lone depth>/<two-layer depth>[s: patchworks][v: vertical faces too][ 2-sided], or "fitted".
std::string variant_name(const SceneVariant& variant);

/// l^2 of a BGR image at scoring size against the normalized camera image.
double l2_of(const cv::Mat& bgr_small, const cv::Mat& camera_normalized);

/// The camera sensor model's score with the world's own mesh rendered instead of the voxel map
/// (a perfect map): tells whether tracking is limited by the map or by the filter. Shaded as the
/// simulator does; `area`: rendered at camera size and area-averaged like the camera image, else
/// one ray per scoring pixel. No pixel is missing, so resampling is never delayed.
class MeshCameraModel final : public localize::SensorModel {
 public:
  MeshCameraModel(const render::TriangleScene& mesh, const render::Lighting& lighting, const sim::RobotRun& run,
                  localize::CameraScoreConfig score, bool area)
      : mesh_(mesh), lighting_(lighting), run_(run), score_(score), area_(area) {}
  void log_likelihood(const localize::Observation& z, std::span<const formats::Pose2> poses,
                      std::span<double> out) const override;
  bool accepts(const localize::Observation& z) const override { return !camera_image(z).empty(); }
  double terms(const localize::Observation&) const override { return double(score_.width * score_.height * 3); }
  std::optional<localize::BatchWeighing> weigh_all(const localize::Observation& z, std::span<const formats::Pose2> poses,
                                                   std::span<double> out) const override;

 private:
  cv::Mat camera_image(const localize::Observation& z) const;  ///< normalized, scoring size

  const render::TriangleScene& mesh_;
  const render::Lighting& lighting_;
  const sim::RobotRun& run_;
  localize::CameraScoreConfig score_;
  bool area_;
};

/// The voxel map's model with one part swapped for the world's mesh (which part of the map limits
/// tracking): the map's pixel classes decide delays and zero weights as in the model; the image
/// scored is one of Mode's.
class HybridModel final : public localize::SensorModel {
 public:
  enum class Mode {
    kMeshWithGaps,       ///< the mesh's render with the map's untextured pixels inpainted (the map's gaps only)
    kMapWithMeshInGaps,  ///< the map's colors where textured, the mesh's elsewhere (the map's textured pixels only)
    kMapColorsOnMesh,    ///< as kMapWithMeshInGaps, the textured pixels colored by the map voxel at the mesh's hit
  };
  /// `voxels`: the map's voxels, needed by kMapColorsOnMesh only.
  HybridModel(const localize::CameraSensorModel& map, const render::TriangleScene& mesh, const render::Lighting& lighting,
              const sim::RobotRun& run, Mode mode, const render::VoxelSceneInput* voxels = nullptr);
  void log_likelihood(const localize::Observation&, std::span<const formats::Pose2>, std::span<double>) const override {}
  bool accepts(const localize::Observation& z) const override { return map_.accepts(z); }
  double terms(const localize::Observation& z) const override { return map_.terms(z); }
  std::optional<localize::BatchWeighing> weigh_all(const localize::Observation& z, std::span<const formats::Pose2> poses,
                                                   std::span<double> out) const override;

 private:
  /// Textured pixels take the color of the map voxel at the mesh's hit (true geometry, map colors).
  void recolor(cv::Mat& image, const cv::Mat& gaps, const formats::CameraConfig& small, const formats::Pose3& T) const;

  const localize::CameraSensorModel& map_;
  const render::TriangleScene& mesh_;
  const render::Lighting& lighting_;
  const sim::RobotRun& run_;
  Mode mode_;
  double res_ = 0.05;                                     ///< [m] the map's voxel edge
  std::unordered_map<std::uint64_t, cv::Vec3b> colors_;  ///< the map's voxel colors (BGR) by packed key
};

}  // namespace texgrid::bench
