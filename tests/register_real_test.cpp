// Registration on real scans recorded by others (../shared/data): PCL's two room scans, MRPT's
// four Kinect views, SUN3D RGB-D frames. Skips when the data folder is absent.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "formats/cloud_io.hpp"
#include "formats/rgbd_frames.hpp"
#include "pipeline/register/registration.hpp"
#include "pipeline/register/rgbd_ingest.hpp"
#include "testing/data_paths.hpp"
#include "testing/register_fixtures.hpp"

namespace texgrid {
namespace {
namespace fs = std::filesystem;
using formats::Pose3;
using test::pose_error;

constexpr double kDeg = M_PI / 180.0;

fs::path real(const char* rel) { return texgrid::testing::real_data(rel); }

#define SKIP_WITHOUT(path) \
  if (!fs::exists(path)) GTEST_SKIP() << (path) << " absent"

formats::ColorCloud read(const fs::path& path) {
  auto r = formats::read_cloud(path);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? r->cloud : formats::ColorCloud{};
}

/// A rotation about an arbitrary axis plus a translation: an initial-pose error in any direction.
Pose3 error_of(double tx, double ty, double tz, double angle_rad) {
  Pose3 E = Pose3::Identity();
  E.linear() = Eigen::AngleAxisd(angle_rad, Eigen::Vector3d(0.3, 1.0, 0.2).normalized()).toRotationMatrix();
  E.translation() = Eigen::Vector3d(tx, ty, tz);
  return E;
}

TEST(RegisterReal, PclRoomScansFromTheTutorialGuessAndAWorseOne) {
  const fs::path dir = real("pcl_room_scans");
  SKIP_WITHOUT(dir);
  pipeline::PreprocessConfig pre;
  pre.voxel_m = 0.1;
  const auto target = pipeline::preprocess_scan(read(dir / "room_scan1.pcd"), pre, "room_scan1");
  const auto source = pipeline::preprocess_scan(read(dir / "room_scan2.pcd"), pre, "room_scan2");
  ASSERT_TRUE(target.ok() && source.ok());
  const Pose3 tutorial = test::station(1.79387, 0.720047, 0.0, 0.6931);
  pipeline::PairConfig config;
  config.levels_m = {0.4, 0.2, 0.1};
  const auto from_tutorial = pipeline::align_pair(*target, *source, tutorial, config);
  ASSERT_TRUE(from_tutorial.ok()) << from_tutorial.failure;
  EXPECT_GT(from_tutorial.fitness, 0.6);
  // The guess is close: the result stays near it.
  EXPECT_LT(pose_error(tutorial, from_tutorial.T_target_source).translation_m, 1.0);
  const Pose3 worse = tutorial * test::station(0.45, -0.4, 0.0, -10.0 * kDeg);
  const auto from_worse = pipeline::align_pair(*target, *source, worse, config);
  ASSERT_TRUE(from_worse.ok()) << from_worse.failure;
  const auto e = pose_error(from_tutorial.T_target_source, from_worse.T_target_source);
  EXPECT_LT(e.translation_m, 0.02);
  EXPECT_LT(e.rotation_rad, 0.3 * kDeg);
}

TEST(RegisterReal, MrptKinectViewsAgreeFromGivenAndPerturbedPoses) {
  const fs::path dir = real("mrpt_pbmap_kinect4");
  SKIP_WITHOUT(dir);
  std::vector<pipeline::ScanInput> scans;
  for (int k = 0; k < 4; ++k) {
    auto pose = formats::read_pose_matrix(dir / ("pose" + std::to_string(k) + ".txt"));
    ASSERT_TRUE(pose.ok()) << pose.error().message;
    scans.push_back({"view" + std::to_string(k), read(dir / ("pointcloud" + std::to_string(k) + ".pcd")), *pose});
  }
  pipeline::RegistrationConfig config;
  // The views span about 1 m at 1 m range: levels fit that scale.
  config.preprocess.voxel_m = config.map_voxel_m = 0.02;
  config.pair.levels_m = {0.08, 0.04, 0.02};
  config.pair.min_fitness = 0.2;
  config.overlap_radius_m = 0.1;
  const auto given = pipeline::register_scans(scans, config);
  ASSERT_TRUE(given.ok()) << given.error().message;
  auto perturbed = scans;
  for (std::size_t k = 1; k < perturbed.size(); ++k)
    perturbed[k].T_world_scanner = scans[k].T_world_scanner * error_of(0.02, -0.02, 0.01, 1.0 * kDeg);
  const auto from_perturbed = pipeline::register_scans(perturbed, config);
  ASSERT_TRUE(from_perturbed.ok()) << from_perturbed.error().message;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const auto& a = given->scans[k];
    ASSERT_TRUE(a.registered) << a.failure;
    EXPECT_GT(a.final_fitness, 0.3) << a.id;
    // The given poses are approximate: registration moves them a little, never far (view2's
    // lies 15 cm from the optimum that the perturbed start reaches too).
    EXPECT_LT(pose_error(scans[k].T_world_scanner, a.T_world_scanner).translation_m, 0.2) << a.id;
    const auto e = pose_error(a.T_world_scanner, from_perturbed->scans[k].T_world_scanner);
    // A mostly planar 1 m scene constrains the views loosely: a few centimetres of slack.
    EXPECT_LT(e.translation_m, 0.04) << a.id;
    EXPECT_LT(e.rotation_rad, 1.0 * kDeg) << a.id;
  }
}

/// SUN3D frames 0, 1, 2 (frame 116 sees too little of them). The geometric optimum lies 2.5 cm /
/// 0.5 deg (frame 1) and 5 cm / 0.9 deg (frame 2) from the published poses whatever the method
/// (GICP and ICP agree to 2 mm, depth scale 0.9-1.1 mm changes nothing), so the perturbed start is
/// checked against the registration from the unperturbed ground truth, and against the ground
/// truth within what it can give.
TEST(RegisterReal, Sun3dFramesRecoverPerturbedGroundTruth) {
  const fs::path dir = real("sun3d_mit76_studyroom");
  SKIP_WITHOUT(dir);
  auto folder = formats::list_rgbd_folder(dir);
  ASSERT_TRUE(folder.ok()) << folder.error().message;
  ASSERT_GE(folder->frames.size(), 3U);
  std::vector<pipeline::ScanInput> exact, perturbed;
  std::vector<Pose3> truth;
  for (std::size_t k = 0; k < 3; ++k) {
    auto frame = formats::read_rgbd_frame(folder->frames[k]);
    ASSERT_TRUE(frame.ok()) << frame.error().message;
    auto scan = pipeline::rgbd_to_cloud(*frame, folder->intrinsics, {});
    ASSERT_TRUE(scan.ok()) << scan.error().message;
    ASSERT_TRUE(scan->pose_known);
    EXPECT_TRUE(scan->cloud.has_colors());
    truth.push_back(scan->T_world_camera);
    exact.push_back({frame->name, scan->cloud, truth[k]});
    const Pose3 initial = k == 0 ? truth[k] : truth[k] * error_of(0.06, -0.05, 0.04, 4.0 * kDeg);
    perturbed.push_back({frame->name, std::move(scan->cloud), initial});
  }
  pipeline::RegistrationConfig config;
  config.preprocess.voxel_m = config.map_voxel_m = 0.03;
  config.pair.levels_m = {0.12, 0.06, 0.03};
  config.overlap_radius_m = 0.15;
  const auto from_truth = pipeline::register_scans(exact, config);
  const auto report = pipeline::register_scans(perturbed, config);
  ASSERT_TRUE(report.ok()) << report.error().message;
  ASSERT_TRUE(from_truth.ok()) << from_truth.error().message;
  for (std::size_t k = 0; k < perturbed.size(); ++k) {
    const auto& s = report->scans[k];
    ASSERT_TRUE(s.registered) << s.failure;
    const auto e = pose_error(from_truth->scans[k].T_world_scanner, s.T_world_scanner);
    // The issue asks for 2 cm / 0.5 deg; the perturbed start lands on the same optimum to 0.1 mm.
    EXPECT_LT(e.translation_m, 0.005) << s.id;
    EXPECT_LT(e.rotation_rad, 0.1 * kDeg) << s.id;
    const auto g = pose_error(truth[k], s.T_world_scanner);
    std::cout << s.id << ": " << 100 * e.translation_m << " cm / " << e.rotation_rad / kDeg << " deg from the unperturbed run, "
              << 100 * g.translation_m << " cm / " << g.rotation_rad / kDeg << " deg from the published pose\n";
    EXPECT_LT(g.translation_m, 0.06) << s.id;
    EXPECT_LT(g.rotation_rad, 1.0 * kDeg) << s.id;
  }
}

}  // namespace
}  // namespace texgrid
