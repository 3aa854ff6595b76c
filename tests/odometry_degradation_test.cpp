// The CARMEN tests' odometry degradation: seeded, a per-step heading bias that accumulates with
// the number of steps (not the distance), slip bursts that over-count the distance, and no drift
// while standing still.
#include <gtest/gtest.h>

#include <cmath>

#include "localize/core/odometry_degradation.hpp"

namespace texgrid::localize {
namespace {

std::vector<formats::Pose2> straight(int steps, double step) {
  std::vector<formats::Pose2> poses;
  for (int i = 0; i <= steps; ++i) poses.push_back({i * step, 0.0, 0.0});
  return poses;
}

TEST(OdometryDegradation, LevelsByNameMildestFirst) {
  ASSERT_EQ(odometry_degradation_levels().size(), 3u);
  double last = 0.0;
  for (const auto name : odometry_degradation_levels()) {
    const auto c = odometry_degradation_level(name);
    ASSERT_TRUE(c);
    EXPECT_GT(c->rotation_sigma, last);
    last = c->rotation_sigma;
  }
  EXPECT_FALSE(odometry_degradation_level("awful"));
}

TEST(OdometryDegradation, SeededAndDifferentPerSeed) {
  const auto c = *odometry_degradation_level("realistic");
  const auto poses = straight(100, 0.5);
  const auto a = degrade_odometry(poses, c, 5), b = degrade_odometry(poses, c, 5), d = degrade_odometry(poses, c, 6);
  EXPECT_EQ(a.back().x, b.back().x);
  EXPECT_EQ(a.back().yaw, b.back().yaw);
  EXPECT_NE(a.back().x, d.back().x);
}

TEST(OdometryDegradation, HeadingBiasIsPerStepNotPerMetre) {
  OdometryDegradationConfig c;
  c.translation_sigma = c.rotation_sigma = c.slip_rate = 0.0;
  c.heading_bias = 0.01;
  // The same 10 m in 10 and in 100 steps: ten times the heading error with ten times the steps.
  const auto coarse = degrade_odometry(straight(10, 1.0), c, 1), fine = degrade_odometry(straight(100, 0.1), c, 1);
  EXPECT_NEAR(coarse.back().yaw, 0.10, 1e-9);
  EXPECT_NEAR(fine.back().yaw, 1.00, 1e-9);
}

TEST(OdometryDegradation, SlipBurstsOverCountTheDistance) {
  OdometryDegradationConfig c;
  c.translation_sigma = c.rotation_sigma = c.heading_bias = c.slip_turn = 0.0;
  c.slip_rate = 1e6, c.slip_length = 1e9, c.slip_excess = 0.3;  // slipping all the way
  const auto out = degrade_odometry(straight(20, 0.5), c, 1);
  EXPECT_NEAR(out.back().x, 1.3 * 10.0, 1e-9);
  c.slip_rate = 0.0;
  EXPECT_NEAR(degrade_odometry(straight(20, 0.5), c, 1).back().x, 10.0, 1e-9);
}

TEST(OdometryDegradation, StandingStillDoesNotDrift) {
  const auto c = *odometry_degradation_level("bad");
  const std::vector<formats::Pose2> still(50, formats::Pose2{1.0, 2.0, 0.3});
  const auto out = degrade_odometry(still, c, 3);
  EXPECT_NEAR(out.back().x, 1.0, 1e-12);
  EXPECT_NEAR(out.back().yaw, 0.3, 1e-12);
}

TEST(OdometryDegradation, ThinningKeepsStepsOfAtLeastTheThreshold) {
  formats::RobotLog log;
  for (int i = 0; i < 100; ++i) {
    formats::LaserScan s;
    s.t = i, s.robot_pose = {0.05 * i, 0.0, 0.0};
    log.scans.push_back(s);
  }
  thin_scans(log, 0.29, 0.2);
  ASSERT_EQ(log.scans.size(), 17u);  // 0, 0.30, 0.60, ..., 4.80 m
  for (std::size_t i = 1; i < log.scans.size(); ++i)
    EXPECT_GE(log.scans[i].robot_pose.x - log.scans[i - 1].robot_pose.x, 0.29);
}

}  // namespace
}  // namespace texgrid::localize
