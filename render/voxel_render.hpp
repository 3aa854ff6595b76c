#pragma once
// Camera views of a VoxelScene: every pixel textured (the voxel's mean color), missing texture or
// missing occupancy (the seed paper's Fig. 7). General pinhole intrinsics, any 6-DoF pose.
#include <cstddef>
#include <opencv2/core.hpp>

#include "formats/camera_config.hpp"
#include "formats/pose.hpp"
#include "render/voxel_scene.hpp"

namespace texgrid::render {

/// A pinhole camera: image size and intrinsics in pixels (pixel centres at integer + 0.5).
struct Pinhole {
  int width = 64, height = 48;  ///< [px]
  double fx = 0.0, fy = 0.0;    ///< [px]
  double cx = 0.0, cy = 0.0;    ///< [px]

  static Pinhole from_camera(const formats::CameraConfig& camera);
  /// The same field of view at another image size (scoring resolution).
  Pinhole scaled(int new_width, int new_height) const;
};

struct VoxelView {
  cv::Mat color;    ///< CV_8UC3 BGR; pixels that are not textured are black
  cv::Mat classes;  ///< CV_8UC1 PixelClass per pixel
  std::size_t textured = 0, missing_texture = 0, missing_occupancy = 0;
  std::size_t pixels() const { return textured + missing_texture + missing_occupancy; }
};

/// Renders the scene from T_world_camera (optical frame: x right, y down, z forward); rays end at
/// max_range_m [m] (farther: missing occupancy).
VoxelView render_voxels(const VoxelScene& scene, const Pinhole& camera, const formats::Pose3& T_world_camera,
                        float max_range_m = 30.0f);

/// The view for people: missing texture yellow, missing occupancy green (BGR, CV_8UC3).
cv::Mat debug_image(const VoxelView& view);

}  // namespace texgrid::render
