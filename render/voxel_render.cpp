#include "render/voxel_render.hpp"

#include <stdexcept>
#include <vector>

namespace texgrid::render {
namespace {
constexpr int kMaxReentries = 4;  ///< boundary faces a ray may cross into known space before it counts as missing
/// Opaque voxel faces, camera-coherent rays; sample() reads no texture coordinates.
constexpr CastOptions kVoxelCast{.pass_transparent = false, .coherent = true, .texture_coordinates = false};
}  // namespace

Pinhole Pinhole::from_camera(const formats::CameraConfig& camera) {
  return {camera.width, camera.height, camera.fx(), camera.fy(), camera.cx(), camera.cy()};
}

Pinhole Pinhole::scaled(int new_width, int new_height) const {
  const double sx = double(new_width) / width, sy = double(new_height) / height;
  return {new_width, new_height, fx * sx, fy * sy, cx * sx, cy * sy};
}

VoxelView render_voxels(const VoxelScene& scene, const Pinhole& camera, const formats::Pose3& T_world_camera,
                        float max_range_m) {
  if (camera.width <= 0 || camera.height <= 0 || !(camera.fx > 0.0) || !(camera.fy > 0.0))
    throw std::invalid_argument("render_voxels: camera without pixels or focal length");
  const std::size_t n = std::size_t(camera.width) * std::size_t(camera.height);
  std::vector<Ray> rays(n);
  const Eigen::Matrix3f R = T_world_camera.linear().cast<float>();
  const Eigen::Vector3f origin = T_world_camera.translation().cast<float>();
  for (int r = 0; r < camera.height; ++r) {
    for (int c = 0; c < camera.width; ++c) {
      const Eigen::Vector3f d((float)((c + 0.5 - camera.cx) / camera.fx), (float)((r + 0.5 - camera.cy) / camera.fy), 1.0f);
      Ray& ray = rays[std::size_t(r) * camera.width + c];
      ray.origin = origin;
      ray.direction = (R * d).normalized();
      ray.t_far = max_range_m;
    }
  }
  std::vector<Hit> hits(n);
  scene.triangles().cast(rays, hits, kVoxelCast);
  // Rays that entered known space from unknown space around the camera go on (voxel_scene.hpp).
  for (int pass = 0; pass < kMaxReentries; ++pass) {
    std::vector<std::size_t> again;
    for (std::size_t i = 0; i < n; ++i)
      if (scene.enters_known_space(hits[i], rays[i].direction)) again.push_back(i);
    if (again.empty()) break;
    std::vector<Ray> next(again.size());
    for (std::size_t k = 0; k < again.size(); ++k) {
      next[k] = rays[again[k]];
      next[k].t_near = hits[again[k]].distance + 1e-4f;
    }
    std::vector<Hit> next_hits(next.size());
    scene.triangles().cast(next, next_hits, kVoxelCast);
    for (std::size_t k = 0; k < again.size(); ++k) rays[again[k]] = next[k], hits[again[k]] = next_hits[k];
  }
  VoxelView view;
  view.color = cv::Mat::zeros(camera.height, camera.width, CV_8UC3);
  view.classes = cv::Mat(camera.height, camera.width, CV_8UC1);
  for (std::size_t i = 0; i < n; ++i) {
    const PixelSample s = scene.sample(hits[i], rays[i].direction);
    const int r = int(i / camera.width), c = int(i % camera.width);
    view.classes.at<std::uint8_t>(r, c) = std::uint8_t(s.cls);
    switch (s.cls) {
      case PixelClass::kTextured:
        view.color.at<cv::Vec3b>(r, c) = cv::Vec3b(s.rgb[2], s.rgb[1], s.rgb[0]);
        ++view.textured;
        break;
      case PixelClass::kMissingTexture: ++view.missing_texture; break;
      case PixelClass::kMissingOccupancy: ++view.missing_occupancy; break;
    }
  }
  return view;
}

cv::Mat debug_image(const VoxelView& view) {
  cv::Mat out = view.color.clone();
  for (int r = 0; r < out.rows; ++r) {
    for (int c = 0; c < out.cols; ++c) {
      const auto cls = PixelClass(view.classes.at<std::uint8_t>(r, c));
      if (cls == PixelClass::kMissingTexture) out.at<cv::Vec3b>(r, c) = cv::Vec3b(0, 255, 255);
      if (cls == PixelClass::kMissingOccupancy) out.at<cv::Vec3b>(r, c) = cv::Vec3b(0, 200, 0);
    }
  }
  return out;
}

}  // namespace texgrid::render
