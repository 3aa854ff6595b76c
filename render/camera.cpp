#include "render/camera.hpp"

#include <tbb/parallel_for.h>

namespace texgrid::render {

std::vector<Ray> camera_rays(const formats::CameraConfig& camera, const formats::Pose3& T_world_camera,
                             float max_range_m) {
  const Eigen::Matrix3f R = T_world_camera.linear().cast<float>();
  const Eigen::Vector3f origin = T_world_camera.translation().cast<float>();
  const double fx = camera.fx(), fy = camera.fy(), cx = camera.cx(), cy = camera.cy();
  std::vector<Ray> rays(static_cast<std::size_t>(camera.width) * camera.height);
  for (int row = 0; row < camera.height; ++row) {
    for (int col = 0; col < camera.width; ++col) {
      const Eigen::Vector3f d_optical(static_cast<float>((col + 0.5 - cx) / fx),
                                      static_cast<float>((row + 0.5 - cy) / fy), 1.0f);
      Ray& r = rays[static_cast<std::size_t>(row) * camera.width + col];
      r.origin = origin;
      r.direction = (R * d_optical).normalized();
      r.t_far = max_range_m;
    }
  }
  return rays;
}

cv::Mat render_image(const TriangleScene& scene, const Lighting& lighting, const formats::CameraConfig& camera,
                     const formats::Pose3& T_world_camera) {
  const std::vector<Ray> rays = camera_rays(camera, T_world_camera);
  const std::vector<Hit> hits = scene.cast(rays, {.pass_transparent = true, .coherent = true});
  cv::Mat image(camera.height, camera.width, CV_8UC3);
  tbb::parallel_for(0, camera.height, [&](int row) {
    for (int col = 0; col < camera.width; ++col) {
      const formats::Rgb c =
          to_rgb8(shade(hits[static_cast<std::size_t>(row) * camera.width + col], scene.materials(), lighting));
      image.at<cv::Vec3b>(row, col) = cv::Vec3b(c.b, c.g, c.r);
    }
  });
  return image;
}

}  // namespace texgrid::render
