// Registration without initial poses on real scans recorded by others (../shared/data): PCL's two
// room scans from identity. Skips when the data folder is absent.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <iostream>

#include "formats/cloud_io.hpp"
#include "pipeline/register/global/global_align.hpp"
#include "pipeline/register/registration.hpp"
#include "tests/register_fixtures.hpp"

namespace texgrid {
namespace {
namespace fs = std::filesystem;
using formats::Pose3;
using test::pose_error;

constexpr double kDeg = M_PI / 180.0;

fs::path real(const char* rel) { return fs::path(TEXGRID_SHARED_DATA) / "real" / rel; }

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
