#pragma once
// The other real sets of ../shared/data with published poses, as registration inputs started from
// those poses moved by the seeded errors of tests/register_seven_scenes.hpp: SUN3D study-room
// frames 0, 1, 2 (frame 116 sees too little of them) and MRPT's four Kinect views. Each comes with
// the registration settings its scale asks for (the tests and bench/register_bench use the same).
#include <filesystem>
#include <string>
#include <vector>

#include "testing/data_paths.hpp"
#include "formats/cloud_io.hpp"
#include "testing/register_seven_scenes.hpp"

namespace texgrid::test {

struct RealSet {
  std::vector<pipeline::ScanInput> scans;  ///< initial = published * seeded_error (scan 0 unmoved: the anchor)
  std::vector<formats::Pose3> published;
  double voxel_m = 0.05;
  std::vector<double> levels_m;
  double overlap_radius_m = 0.5;
};

inline std::filesystem::path real_data(const char* name) {
  return texgrid::testing::real_data(name);
}

inline void add_seeded(RealSet& set, std::string id, formats::ColorCloud cloud, const formats::Pose3& published,
                       double shift_m, double turn_rad) {
  const int k = static_cast<int>(set.scans.size());
  const formats::Pose3 start = k == 0 ? published : published * seeded_error(k, shift_m, turn_rad);
  set.scans.push_back({std::move(id), std::move(cloud), start});
  set.published.push_back(published);
}

/// SUN3D mit_76_studyroom frames 0, 1, 2 (Xtion, 3 cm voxels); empty when absent.
inline RealSet sun3d_frames(double shift_m, double turn_rad) {
  RealSet out{{}, {}, 0.03, {0.12, 0.06, 0.03}, 0.15};
  auto folder = formats::list_rgbd_folder(real_data("sun3d_mit76_studyroom"));
  if (!folder || folder->frames.size() < 3) return {};
  for (std::size_t k = 0; k < 3; ++k) {
    auto frame = formats::read_rgbd_frame(folder->frames[k]);
    if (!frame || !frame->T_world_camera) return {};
    auto scan = pipeline::rgbd_to_cloud(*frame, folder->intrinsics, {});
    if (!scan) return {};
    add_seeded(out, frame->name, std::move(scan->cloud), *frame->T_world_camera, shift_m, turn_rad);
  }
  return out;
}

/// MRPT pbmap-demos Kinect views 0-3 (160 x 120, about 1 m of desk and wall: 2 cm voxels) with
/// their approximate published poses; empty when absent.
inline RealSet mrpt_views(double shift_m, double turn_rad) {
  RealSet out{{}, {}, 0.02, {0.08, 0.04, 0.02}, 0.1};
  const auto dir = real_data("mrpt_pbmap_kinect4");
  for (int k = 0; k < 4; ++k) {
    auto pose = formats::read_pose_matrix(dir / ("pose" + std::to_string(k) + ".txt"));
    auto cloud = formats::read_cloud(dir / ("pointcloud" + std::to_string(k) + ".pcd"));
    if (!pose || !cloud) return {};
    add_seeded(out, "view" + std::to_string(k), std::move(cloud->cloud), *pose, shift_m, turn_rad);
  }
  return out;
}

/// The registration settings of a set: its voxel and levels, the command's defaults otherwise.
inline pipeline::RegistrationConfig real_set_config(double voxel_m, const std::vector<double>& levels_m,
                                                    double overlap_radius_m) {
  pipeline::RegistrationConfig config;
  config.preprocess.voxel_m = config.map_voxel_m = voxel_m;
  config.pair.levels_m = levels_m;
  config.pair.min_fitness = 0.2;
  config.overlap_radius_m = overlap_radius_m;
  return config;
}

}  // namespace texgrid::test
