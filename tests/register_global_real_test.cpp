// Registration without initial poses on real scans recorded by others (../shared/data): PCL's two
// room scans from identity, 7-Scenes frames and MRPT's Kinect views shuffled without poses. Skips
// when the data folder is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <numeric>
#include <random>

#include "formats/cloud_io.hpp"
#include "formats/rgbd_frames.hpp"
#include "pipeline/register/global/global_align.hpp"
#include "pipeline/register/global/robust_estimate.hpp"
#include "pipeline/register/global/unposed_registration.hpp"
#include "pipeline/register/rgbd_ingest.hpp"
#include "pipeline/register/registration.hpp"
#include "testing/data_paths.hpp"
#include "testing/register_fixtures.hpp"

namespace texgrid {
namespace {
namespace fs = std::filesystem;
using formats::Pose3;
using test::pose_error;

constexpr double kDeg = M_PI / 180.0;

fs::path real(const char* rel) { return texgrid::testing::real_data(rel); }

formats::ColorCloud read(const fs::path& path) {
  auto r = formats::read_cloud(path);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? r->cloud : formats::ColorCloud{};
}

/// The pair from identity, 6-DoF and upright, lands within 2 cm / 0.5 deg of where GICP takes PCL's
/// tutorial guess (the answer: translation (1.97, 0.06, 0.03) m, yaw 40.8 deg), and within a few
/// cm of those published figures. Identity itself is 2 m / 41 deg off (register stops there).
TEST(RegisterGlobalReal, PclRoomScansFromIdentity) {
  const fs::path dir = real("pcl_room_scans");
  if (!fs::exists(dir)) GTEST_SKIP() << dir << " absent";
  pipeline::PreprocessConfig pre;
  const auto target = pipeline::preprocess_scan(read(dir / "room_scan1.pcd"), pre, "room_scan1");
  const auto source = pipeline::preprocess_scan(read(dir / "room_scan2.pcd"), pre, "room_scan2");
  ASSERT_TRUE(target.ok() && source.ok());
  pipeline::PairConfig pair;  // register's defaults: 0.4, 0.1, 0.05 m
  const auto t = pipeline::prepare_cloud(*target, pair), s = pipeline::prepare_cloud(*source, pair);
  const auto reference = pipeline::align_prepared(t, s, test::station(1.79387, 0.720047, 0.0, 0.6931), pair);
  ASSERT_TRUE(reference.ok()) << reference.failure;
  const Pose3 published = test::station(1.97, 0.06, 0.03, 40.8 * kDeg);
  EXPECT_LT(pose_error(published, reference.T_target_source).translation_m, 0.03);
  const auto identity = pipeline::align_prepared(t, s, Pose3::Identity(), pair);
  EXPECT_FALSE(identity.ok());  // the baseline: from identity GICP alone does not get there
  for (const bool upright : {false, true}) {
    pipeline::global::GlobalPairConfig config;
    config.upright = upright;
    const auto start = std::chrono::steady_clock::now();
    const double voxel = std::max(pipeline::global::feature_voxel(*target, config.target_points),
                                  pipeline::global::feature_voxel(*source, config.target_points));
    const auto ft = pipeline::global::scan_features(*target, voxel, config);
    const auto fs = pipeline::global::scan_features(*source, voxel, config);
    const auto r = pipeline::global::register_pair_without_guess(t, s, ft, fs, config, pair);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(r.ok()) << r.estimate.failure << " / " << r.refined.failure;
    const auto coarse = pose_error(reference.T_target_source, r.estimate.T_target_source);
    const auto e = pose_error(reference.T_target_source, r.refined.T_target_source);
    std::cout << (upright ? "upright" : "6-DoF") << ": voxel " << voxel << " m, " << ft.points.size() << "/"
              << fs.points.size() << " features, " << r.estimate.matches << " matches, clique " << r.estimate.clique
              << ", inliers " << r.estimate.inliers << "; estimate off by " << coarse.translation_m << " m / "
              << coarse.rotation_rad / kDeg << " deg, refined " << e.translation_m << " m / " << e.rotation_rad / kDeg
              << " deg, fitness " << r.refined.fitness << ", " << seconds << " s\n";
    EXPECT_LT(e.translation_m, 0.02) << upright;
    EXPECT_LT(e.rotation_rad, 0.5 * kDeg) << upright;
    EXPECT_LT(pose_error(published, r.refined.T_target_source).translation_m, 0.03) << upright;
  }
}

}  // namespace
}  // namespace texgrid

namespace texgrid {
namespace {

struct TrajectoryErrors {
  double median_m = 0.0, worst_m = 0.0;
  std::size_t placed = 0;
  std::vector<double> per_scan_m;  ///< per registered scan, in input order
};

/// Translation errors of every registered scan against `truth` after the rigid motion that best
/// lays the registered positions onto the true ones (ATE: registration without poses has no world
/// frame of its own).
TrajectoryErrors errors_against(const pipeline::RegistrationReport& report, const std::vector<Pose3>& truth) {
  std::vector<Eigen::Vector3d> est, ref;
  for (std::size_t k = 0; k < truth.size(); ++k)
    if (report.scans[k].registered) {
      est.push_back(report.scans[k].T_world_scanner.translation());
      ref.push_back(truth[k].translation());
    }
  TrajectoryErrors out;
  out.placed = est.size();
  if (est.empty()) return out;
  const Pose3 D = est.size() < 3 ? Pose3(truth[report.order.front()] * report.scans[report.order.front()].T_world_scanner.inverse())
                                 : pipeline::global::weighted_rigid_fit(est, ref, std::vector<double>(est.size(), 1.0), false);
  std::vector<double> e;
  for (std::size_t k = 0; k < est.size(); ++k) e.push_back((D * est[k] - ref[k]).norm());
  out.per_scan_m = e;
  std::sort(e.begin(), e.end());
  out.median_m = e[e.size() / 2];
  out.worst_m = e.back();
  return out;
}

/// 7-Scenes redkitchen, second half, every 30th frame (500, 530, ..., 980): all poses unknown,
/// order shuffled. Every frame is placed; median <= 6 cm, worst <= 20 cm of the published poses.
TEST(RegisterGlobalReal, SevenScenesEveryThirtiethFrameShuffledWithoutPoses) {
  const fs::path dir = real("7scenes_redkitchen_second_half");
  if (!fs::exists(dir)) GTEST_SKIP() << dir << " absent";
  auto folder = formats::list_rgbd_folder(dir, 3);  // the folder holds every 10th frame
  ASSERT_TRUE(folder.ok()) << folder.error().message;
  std::vector<pipeline::ScanInput> scans;
  std::vector<Pose3> truth;
  for (const auto& files : folder->frames) {
    auto frame = formats::read_rgbd_frame(files);
    ASSERT_TRUE(frame.ok()) << frame.error().message;
    auto scan = pipeline::rgbd_to_cloud(*frame, folder->intrinsics, {});
    ASSERT_TRUE(scan.ok()) << scan.error().message;
    ASSERT_TRUE(scan->pose_known);
    truth.push_back(scan->T_world_camera);
    scans.push_back({frame->name, std::move(scan->cloud), Pose3::Identity()});
  }
  ASSERT_EQ(scans.size(), 17u);
  std::vector<std::size_t> perm(scans.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937_64(25));
  std::vector<pipeline::ScanInput> shuffled;
  std::vector<Pose3> shuffled_truth;
  for (const auto k : perm) {
    shuffled.push_back(scans[k]);
    shuffled_truth.push_back(truth[k]);
  }
  pipeline::RegistrationConfig config;  // register's defaults
  const auto report = pipeline::global::register_without_poses(
      shuffled, std::vector<std::optional<Pose3>>(shuffled.size()), config, {});
  ASSERT_TRUE(report.ok()) << report.error().message;
  std::size_t kept = 0;
  for (const auto& p : report->candidates) kept += p.kept;
  const auto e = errors_against(report->registration, shuffled_truth);
  std::cout << "7-Scenes: " << e.placed << "/" << shuffled.size() << " placed, " << kept << "/"
            << report->candidates.size() << " pairs kept, median " << e.median_m << " m, worst " << e.worst_m << " m\n";
  for (const auto& s : report->registration.scans) EXPECT_TRUE(s.registered) << s.id << ": " << s.failure;
  EXPECT_LE(e.median_m, 0.06);
  EXPECT_LE(e.worst_m, 0.20);
}

/// MRPT's four Kinect views from identity, order reversed. A mostly planar 1 m scene at 160 x 120:
/// the default 2 cm features match views 2 and 3; view 1's pairs fail there and are found with
/// the retry's 3 cm features. View 0 sees only a wall of posters, flat to FPFH at every scale: its
/// pair with view 1 is found by the colour keypoints, and the colored ICP at the end holds it
/// (and view 1) where GICP slid along the wall. Every view is placed where the published
/// (approximate) poses put it.
TEST(RegisterGlobalReal, MrptKinectViewsWithoutPoses) {
  const fs::path dir = real("mrpt_pbmap_kinect4");
  if (!fs::exists(dir)) GTEST_SKIP() << dir << " absent";
  std::vector<pipeline::ScanInput> scans;
  std::vector<Pose3> truth;
  for (int k = 3; k >= 0; --k) {
    auto pose = formats::read_pose_matrix(dir / ("pose" + std::to_string(k) + ".txt"));
    ASSERT_TRUE(pose.ok()) << pose.error().message;
    truth.push_back(*pose);
    scans.push_back({"view" + std::to_string(k), read(dir / ("pointcloud" + std::to_string(k) + ".pcd")), Pose3::Identity()});
  }
  pipeline::RegistrationConfig config;  // as register_real_test's run from the given poses
  config.preprocess.voxel_m = config.map_voxel_m = 0.02;
  config.pair.levels_m = {0.08, 0.04, 0.02};
  config.pair.min_fitness = 0.2;
  config.overlap_radius_m = 0.1;
  const auto report =
      pipeline::global::register_without_poses(scans, std::vector<std::optional<Pose3>>(scans.size()), config, {});
  ASSERT_TRUE(report.ok()) << report.error().message;
  const auto e = errors_against(report->registration, truth);
  std::cout << "MRPT: " << e.placed << "/4 placed, median " << e.median_m << " m, worst " << e.worst_m << " m; per view (3..0):";
  for (const double d : e.per_scan_m) std::cout << " " << d;
  std::cout << "\n";
  for (const auto& p : report->candidates)
    std::cout << "  " << scans[p.source].id << " -> " << scans[p.target].id << ": " << p.estimate.inliers
              << " inliers, fitness " << p.refined.fitness << (p.kept ? " kept" : " dropped: " + p.why) << "\n";
  for (const auto& s : report->registration.scans) EXPECT_TRUE(s.registered) << s.id << ": " << s.failure;
  EXPECT_EQ(e.placed, 4u);
  EXPECT_LE(e.median_m, 0.06);
  EXPECT_LE(e.worst_m, 0.20);
}

}  // namespace
}  // namespace texgrid
