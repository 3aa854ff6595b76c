// A level map frame: the real 7-Scenes kitchen (handheld Kinect, its world not gravity-aligned)
// and a tilted synthetic room, rotated so that the floor is z = 0. The floor's normal is checked
// by a least-squares fit of the levelled points near z = 0; the synthetic room also against the
// tilt it was given, the kitchen against the cameras' heights above the floor.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <iostream>

#include "formats/cloud_ops.hpp"
#include "pipeline/register/level_frame.hpp"
#include "testing/register_fixtures.hpp"
#include "testing/register_seven_scenes.hpp"

namespace texgrid {
namespace {
using formats::Pose3;
constexpr double kDeg = M_PI / 180.0;

/// Angle between the least-squares normal of the points within 3 cm of z = 0 and the z axis.
double floor_tilt_rad(const formats::ColorCloud& levelled) {
  std::size_t n = 0;
  const Eigen::Vector3d normal = pipeline::refit_plane_normal(levelled, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                                                              0.03, &n);
  EXPECT_GT(n, 100U);
  return std::acos(std::min(1.0, std::abs(normal.z())));
}

TEST(LevelFrame, SevenScenesKitchenFloorBecomesZZero) {
  const auto set = test::seven_scenes(3, 0.0, 0.0);
  if (set.scans.empty()) GTEST_SKIP() << test::seven_scenes_dir() << " absent";
  formats::ColorCloud map;
  for (std::size_t k = 0; k < set.scans.size(); ++k) {
    const auto w = formats::transformed(formats::voxel_downsample(set.scans[k].cloud, 0.05), set.published[k]);
    map.points.insert(map.points.end(), w.points.begin(), w.points.end());
  }
  const auto level = pipeline::find_level_frame(map, set.published);
  std::cout << level.source << ", " << level.floor_points << " floor points, tilt " << level.tilt_rad / kDeg << " deg\n";
  ASSERT_EQ(level.source, "floor plane");
  EXPECT_GT(level.tilt_rad, 20.0 * kDeg);  // the published frame is far from level
  const auto levelled = formats::transformed(map, level.T_levelled_world);
  EXPECT_LT(floor_tilt_rad(levelled), 1.0 * kDeg);
  // Every camera is above the floor (a handheld Kinect: 1.2 - 1.8 m).
  for (const auto& T : set.published) {
    const double z = (level.T_levelled_world * T).translation().z();
    EXPECT_GT(z, 1.0);
    EXPECT_LT(z, 2.0);
  }
}

/// The synthetic room (floor z = 0, walls vertical) tilted 25 deg about a skew axis and seen from
/// three stations: levelling undoes the tilt.
TEST(LevelFrame, TiltedRoomIsLevelledOnItsFloor) {
  const auto room = test::make_room(0.08F);
  Pose3 tilt = Pose3::Identity();
  tilt.linear() = Eigen::AngleAxisd(25.0 * kDeg, Eigen::Vector3d(1.0, 0.4, 0.0).normalized()).toRotationMatrix();
  tilt.translation() = Eigen::Vector3d(0.3, -0.2, 0.7);
  formats::ColorCloud map;
  std::vector<Pose3> sensors;
  for (int k = 0; k < 3; ++k) {
    const Pose3 station = test::station(3.0 + 2.0 * k, 3.0 + 0.5 * k, 1.5, 0.4 * k);
    const auto view = test::view_from(room, station, 6.0, 0.002, k);
    const auto w = formats::transformed(view, tilt * station);
    map.points.insert(map.points.end(), w.points.begin(), w.points.end());
    sensors.push_back(tilt * station);
  }
  const auto level = pipeline::find_level_frame(map, sensors);
  ASSERT_EQ(level.source, "floor plane");
  EXPECT_NEAR(level.tilt_rad, 25.0 * kDeg, 0.2 * kDeg);
  const Pose3 undo = level.T_levelled_world * tilt;  // room frame -> levelled: a yaw and a shift, no tilt
  EXPECT_LT(std::acos(std::min(1.0, undo.linear()(2, 2))), 0.2 * kDeg);
  EXPECT_NEAR(undo.translation().z(), 0.0, 0.01);  // the floor at z = 0
  EXPECT_LT(floor_tilt_rad(formats::transformed(map, level.T_levelled_world)), 0.2 * kDeg);
}

}  // namespace
}  // namespace texgrid
