#pragma once
// Pinhole cameras: one ray per pixel centre for a formats::CameraConfig at any 6-DoF pose, and
// a rendered color image. Optical frame: x right, y down, z forward.
#include <opencv2/core.hpp>
#include <vector>

#include "formats/camera_config.hpp"
#include "formats/pose.hpp"
#include "render/shading.hpp"
#include "render/triangle_scene.hpp"

namespace texgrid::render {

/// Rays through every pixel centre, row-major (index = row * width + col), from T_world_camera's
/// origin; `max_range_m` bounds them [m].
std::vector<Ray> camera_rays(const formats::CameraConfig& camera, const formats::Pose3& T_world_camera,
                             float max_range_m = 100.0f);

/// Renders the scene as the camera sees it: CV_8UC3, BGR (OpenCV's order), glass see-through.
cv::Mat render_image(const TriangleScene& scene, const Lighting& lighting, const formats::CameraConfig& camera,
                     const formats::Pose3& T_world_camera);

}  // namespace texgrid::render
