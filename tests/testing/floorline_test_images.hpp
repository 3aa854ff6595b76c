#pragma once
// Synthetic camera images for the floorline tests: a flat floor of one color meeting a wall of
// another at a known place, rendered with CameraConfig::T_base_camera() (independent of the
// back-projection under test).
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <random>

#include "formats/camera_config.hpp"

namespace texgrid::test {

inline const cv::Vec3b kFloorBgr(60, 120, 180);   // orange-brown floor: hue < saturation
inline const cv::Vec3b kWallBgr(200, 190, 170);   // pale blue-gray wall

/// Where the viewing ray of pixel (col, row) meets the floor z = 0 (robot frame), if it does.
inline bool floor_hit(const formats::CameraConfig& cam, int col, int row, Eigen::Vector3d& hit) {
  const Eigen::Vector3d d_opt((col + 0.5 - cam.cx()) / cam.fx(), (row + 0.5 - cam.cy()) / cam.fy(), 1.0);
  const formats::Pose3 T = cam.T_base_camera();
  const Eigen::Vector3d d = T.linear() * d_opt;
  if (d.z() >= 0.0) return false;
  hit = T.translation() + d * (-T.translation().z() / d.z());
  return true;
}

/// Floor up to a wall whose base is the line x = wall_x_m (robot frame), wall beyond it.
inline cv::Mat render_wall_image(const formats::CameraConfig& cam, double wall_x_m) {
  cv::Mat image(cam.height, cam.width, CV_8UC3);
  for (int r = 0; r < cam.height; ++r) {
    for (int c = 0; c < cam.width; ++c) {
      Eigen::Vector3d hit;
      const bool floor = floor_hit(cam, c, r, hit) && hit.x() < wall_x_m;
      image.at<cv::Vec3b>(r, c) = floor ? kFloorBgr : kWallBgr;
    }
  }
  return image;
}

/// Floor below `boundary_row`, wall from that row up.
inline cv::Mat render_row_image(int width, int height, int boundary_row) {
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(kWallBgr[0], kWallBgr[1], kWallBgr[2]));
  image.rowRange(boundary_row, height).setTo(cv::Scalar(kFloorBgr[0], kFloorBgr[1], kFloorBgr[2]));
  return image;
}

/// Adds zero-mean Gaussian noise of `sigma` gray levels to every channel.
inline void add_noise(cv::Mat& image, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  for (auto it = image.begin<cv::Vec3b>(); it != image.end<cv::Vec3b>(); ++it) {
    for (int k = 0; k < 3; ++k) (*it)[k] = cv::saturate_cast<std::uint8_t>((*it)[k] + noise(rng));
  }
}

}  // namespace texgrid::test
