#pragma once
// The real 7-Scenes redkitchen frames in ../shared/data (Kinect, handheld, KinectFusion poses) as
// registration inputs, started from the published poses moved by a fixed, seeded set of errors:
// the same errors in the tests, in bench/register_bench and in bench/open3d_icp.py's checks.
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "testing/data_paths.hpp"
#include "formats/pose.hpp"
#include "formats/rgbd_frames.hpp"
#include "pipeline/register/registration.hpp"
#include "pipeline/register/rgbd_ingest.hpp"

namespace texgrid::test {

inline std::filesystem::path seven_scenes_dir() {
  return texgrid::testing::real_data("7scenes_redkitchen_second_half");
}

/// The k-th of a golden-angle sequence of unit vectors (evenly spread over the sphere, no RNG, so
/// that other tools reproduce it exactly).
inline Eigen::Vector3d spread_unit(int k) {
  const double golden = 0.6180339887498949;
  const double z = 1.0 - 2.0 * std::fmod(k * golden, 1.0);
  const double phi = k * 2.399963229728653;
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

/// Scan k's start-pose error (camera frame, applied on the right): exactly shift_m along
/// spread_unit(k) and turn_rad about spread_unit(k + 7).
inline formats::Pose3 seeded_error(int k, double shift_m, double turn_rad) {
  formats::Pose3 E = formats::Pose3::Identity();
  E.linear() = Eigen::AngleAxisd(turn_rad, spread_unit(k + 7)).toRotationMatrix();
  E.translation() = shift_m * spread_unit(k);
  return E;
}

struct SevenScenes {
  std::vector<pipeline::ScanInput> scans;  ///< initial = published * seeded_error (scan 0 unmoved: the anchor)
  std::vector<formats::Pose3> published;
};

/// Every `stride`-th frame (stride 3: 17 frames 500, 530, ..., 980); empty when the data is absent
/// or unreadable.
inline SevenScenes seven_scenes(int stride, double shift_m, double turn_rad) {
  SevenScenes out;
  auto folder = formats::list_rgbd_folder(seven_scenes_dir(), stride);
  if (!folder) return out;
  for (std::size_t k = 0; k < folder->frames.size(); ++k) {
    auto frame = formats::read_rgbd_frame(folder->frames[k]);
    if (!frame || !frame->T_world_camera) return {};
    auto scan = pipeline::rgbd_to_cloud(*frame, folder->intrinsics, {});
    if (!scan) return {};
    const formats::Pose3 truth = *frame->T_world_camera;
    const formats::Pose3 start = k == 0 ? truth : truth * seeded_error(static_cast<int>(k), shift_m, turn_rad);
    out.scans.push_back({frame->name, std::move(scan->cloud), start});
    out.published.push_back(truth);
  }
  return out;
}

}  // namespace texgrid::test
