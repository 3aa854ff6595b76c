// Registration without initial poses where shape features see nothing: colour keypoints on a
// textured wall (FPFH is blind there) and colored ICP holding a wall that planes let slide.
#include <gtest/gtest.h>

#include <random>

#include "pipeline/register/colored_icp.hpp"
#include "pipeline/register/global/global_align.hpp"
#include "testing/register_fixtures.hpp"

namespace texgrid {
namespace {
using formats::Pose3;
using test::pose_error;

constexpr double kDeg = M_PI / 180.0;

/// A 2 m x 1.5 m wall of gray discs (posters) 1 m in front of a 160 x 120 camera at `T_wall_camera`
/// (the wall is z = 0 of its frame, the camera looks along +z at it): the points the camera's
/// pixels hit, in the camera's frame, with the texture's color.
formats::ColorCloud textured_wall_seen_from(const Pose3& T_wall_camera) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> x(-1.0, 1.0), y(-0.75, 0.75), radius(0.02, 0.07), gray(0.0, 255.0);
  struct Disc {
    Eigen::Vector2d c;
    double r;
    std::uint8_t g;
  };
  std::vector<Disc> discs;
  for (int k = 0; k < 250; ++k) discs.push_back({{x(rng), y(rng)}, radius(rng), static_cast<std::uint8_t>(gray(rng))});
  formats::ColorCloud cloud;
  const double f = 130.0;  // [px] about the Kinect's 160 x 120 field of view
  for (int r = 0; r < 120; ++r)
    for (int c = 0; c < 160; ++c) {
      const Eigen::Vector3d ray_camera((c - 79.5) / f, (r - 59.5) / f, 1.0);
      const Eigen::Vector3d o = T_wall_camera.translation(), d = T_wall_camera.linear() * ray_camera;
      if (std::abs(d.z()) < 1e-9) continue;
      const double s = (1.0 - o.z()) / d.z();  // the wall: z = 1 in its frame
      const Eigen::Vector3d hit = o + s * d;
      if (s <= 0.0 || std::abs(hit.x()) > 1.0 || std::abs(hit.y()) > 0.75) continue;
      std::uint8_t g = 200;
      for (const auto& disc : discs)
        if ((hit.head<2>() - disc.c).norm() < disc.r) g = disc.g;
      cloud.points.push_back((T_wall_camera.inverse() * hit).cast<float>());
      cloud.colors.push_back({g, g, g});
    }
  return cloud;
}

/// A textured plane seen by two cameras 0.25 m / 14 deg apart: FPFH has nothing to go by on a
/// plane, the colour keypoints put the second view within 2 cm / 1 deg of the truth.
TEST(ImageFeatures, TexturedWallWhereFpfhIsBlind) {
  const Pose3 A = Pose3::Identity();
  Pose3 B = Pose3::Identity();
  B.linear() = Eigen::AngleAxisd(14 * kDeg, Eigen::Vector3d(0.2, 1.0, 0.3).normalized()).toRotationMatrix();
  B.translation() = Eigen::Vector3d(0.2, -0.1, 0.1);
  const auto a = textured_wall_seen_from(A), b = textured_wall_seen_from(B);
  ASSERT_GT(a.size(), 15000u);
  ASSERT_GT(b.size(), 15000u);
  const Pose3 truth = A.inverse() * B;
  pipeline::global::GlobalPairConfig config;
  const double voxel = 0.02;
  const auto fpfh = pipeline::global::estimate_from_features(pipeline::global::scan_features(a, voxel, config),
                                                             pipeline::global::scan_features(b, voxel, config), config);
  const auto fpfh_error = pose_error(truth, fpfh.T_target_source);
  EXPECT_TRUE(!fpfh.ok() || fpfh_error.translation_m > 0.05 || fpfh_error.rotation_rad > 2 * kDeg)
      << "FPFH found the plane's pose: the test shows nothing";
  const auto ia = pipeline::global::image_features(a), ib = pipeline::global::image_features(b);
  EXPECT_GT(ia.points.size(), 100u);
  EXPECT_GT(ib.points.size(), 100u);
  const auto r = pipeline::global::estimate_from_image_features(ia, ib, config, 0.8, voxel);
  ASSERT_TRUE(r.ok()) << r.failure;
  const auto e = pose_error(truth, r.T_target_source);
  EXPECT_LT(e.translation_m, 0.02);
  EXPECT_LT(e.rotation_rad, 1.0 * kDeg);
  EXPECT_GE(r.inliers, 10u);
  // A wide scan (points all around the sensor) is no camera's view: no image keypoints.
  formats::ColorCloud around = a;
  for (auto p : a.points) around.points.push_back(-p);
  around.colors.insert(around.colors.end(), a.colors.begin(), a.colors.end());
  EXPECT_TRUE(pipeline::global::image_features(around).empty());
  formats::ColorCloud gray_less = a;
  gray_less.colors.clear();
  EXPECT_TRUE(pipeline::global::image_features(gray_less).empty());
}

/// Colored ICP (Park, Zhou, Koltun 2017) on the same wall, started 6 cm / 3 deg off in the wall's
/// plane: the point-to-plane term alone (lambda 1) leaves the in-plane error where it was, the
/// joint objective brings it within 1 cm / 0.3 deg.
TEST(ColoredIcp, HoldsATexturedWallWherePlanesSlide) {
  Pose3 B = Pose3::Identity();
  B.linear() = Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  B.translation() = Eigen::Vector3d(0.1, 0.05, 0.0);
  pipeline::PreprocessConfig pre;
  pre.voxel_m = 0.01;
  pre.normal_neighbors = 0;
  const auto a = pipeline::preprocess_scan(textured_wall_seen_from(Pose3::Identity()), pre, "a");
  const auto b = pipeline::preprocess_scan(textured_wall_seen_from(B), pre, "b");
  ASSERT_TRUE(a.ok() && b.ok());
  Pose3 off = Pose3::Identity();  // in the wall's plane (z = 1 in a's frame): x, y and a turn about z
  off.linear() = Eigen::AngleAxisd(3 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  off.translation() = Eigen::Vector3d(0.05, -0.03, 0.0);
  const Pose3 guess = off * B;
  pipeline::ColoredIcpConfig config;
  config.levels_m = {0.04, 0.02};
  const auto colored = pipeline::colored_icp(*a, *b, guess, config);
  ASSERT_TRUE(colored.ok()) << colored.failure;
  config.lambda_geometric = 1.0;
  const auto planes = pipeline::colored_icp(*a, *b, guess, config);
  const auto start = pose_error(B, guess), e = pose_error(B, colored.T_target_source), g = pose_error(B, planes.T_target_source);
  EXPECT_LT(e.translation_m, 0.01);
  EXPECT_LT(e.rotation_rad, 0.3 * kDeg);
  EXPECT_GT(g.translation_m, 0.5 * start.translation_m);  // the baseline: the planes leave it there
  EXPECT_GT(colored.fitness, 0.5);
  formats::ColorCloud gray_less = *b;
  gray_less.colors.clear();
  EXPECT_FALSE(pipeline::colored_icp(*a, gray_less, guess).ok());
}

}  // namespace
}  // namespace texgrid
