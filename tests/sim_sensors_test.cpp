// The simulated sensors against the world they look at: laser ranges vs analytic distances,
// scanner points on the surfaces, no returns from glass, colors from the texture, a collision-free
// robot path, odometry noise growing with distance as configured.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "render/camera.hpp"
#include "sim/obstacles.hpp"
#include "sim/robot_sim.hpp"
#include "sim/scanner_sim.hpp"
#include "sim/world_mesh.hpp"
#include "testing/sim_fixtures.hpp"

namespace texgrid::sim {
namespace {

render::TriangleScene scene_of(const World& world) {
  auto scene = render::TriangleScene::build(build_world_mesh(world), world.materials);
  EXPECT_TRUE(scene.ok()) << scene.error().message;
  return std::move(scene).value();
}

/// Distance from p along direction d (unit, horizontal) to the box room's inner faces.
double box_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& d) {
  double t = 1e9;
  for (int k = 0; k < 2; ++k) {
    const double lo = 0.1, hi = k == 0 ? 5.9 : 3.9;
    if (std::abs(d[k]) > 1e-9) t = std::min(t, ((d[k] > 0 ? hi : lo) - p[k]) / d[k]);
  }
  return t;
}

TEST(LaserSim, RangesMatchAnalyticDistancesToNoise) {
  const World world = testing::box_room();
  const auto scene = scene_of(world);
  LaserConfig laser;
  laser.max_range_m = 10.0;  // see every wall
  const formats::Pose2 pose{2.2, 1.7, 0.3};
  const std::vector<float> ranges = simulate_laser(scene, pose, laser, 42, 0);
  ASSERT_EQ(ranges.size(), 682u);
  const Eigen::Vector2d origin(pose.x + 0.1 * std::cos(pose.yaw), pose.y + 0.1 * std::sin(pose.yaw));
  std::vector<double> z;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const double bearing = pose.yaw - 2.0 * M_PI / 3.0 + (4.0 * M_PI / 3.0) * double(i) / 681.0;
    const double expected = box_distance(origin, {std::cos(bearing), std::sin(bearing)});
    const double sigma = expected < 1.0 ? 0.01 : 0.01 * expected;
    z.push_back((ranges[i] - expected) / sigma);
    EXPECT_LT(std::abs(z.back()), 5.0) << "beam " << i << ": " << ranges[i] << " vs " << expected;
  }
  const double mean = std::accumulate(z.begin(), z.end(), 0.0) / z.size();
  double var = 0.0;
  for (double v : z) var += (v - mean) * (v - mean);
  var /= z.size();
  EXPECT_NEAR(mean, 0.0, 0.2);
  EXPECT_NEAR(std::sqrt(var), 1.0, 0.15) << "noise as configured";
}

TEST(LaserSim, MaxRangeWhenNothingWithinReach) {
  const World world = testing::box_room();
  const auto scene = scene_of(world);
  LaserConfig laser;  // 4 m
  const std::vector<float> ranges = simulate_laser(scene, {0.5, 2.0, 0.0}, laser, 1, 0);
  const float ahead = ranges[341];  // straight ahead: 5.3 m to the east wall
  EXPECT_FLOAT_EQ(ahead, 4.0f);
  EXPECT_LT(ranges[0], 4.0f);
}

struct ScanFixture : ::testing::Test {
  World world = testing::box_room();
  render::TriangleScene scene = scene_of(world);
  formats::Pose3 T = formats::Pose3::Identity();
  formats::ColorCloud cloud;
  void SetUp() override {
    T.translation() = Eigen::Vector3d(2.0, 2.0, 1.5);
    T.linear() = Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    ScannerConfig config;
    config.angular_step_deg = 1.0;
    cloud = simulate_scan(scene, world.lighting, T, config, 7, 0);
  }
  Eigen::Vector3d world_point(std::size_t i) const { return T * cloud.points[i].cast<double>(); }
};

TEST_F(ScanFixture, PointsLieOnTheWorldSurfaces) {
  ASSERT_GT(cloud.size(), 20000u);
  ASSERT_TRUE(cloud.valid());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = world_point(i);
    double d = std::min({std::abs(p.x() - 0.1), std::abs(p.x() - 5.9), std::abs(p.y() - 0.1), std::abs(p.y() - 3.9),
                         std::abs(p.z())});
    if (p.x() > 5.85)  // the window's reveal
      d = std::min({d, std::abs(p.y() - 1.0), std::abs(p.y() - 3.0), std::abs(p.z() - 0.5), std::abs(p.z() - 2.0)});
    ASSERT_LT(d, 5 * 0.006) << "point " << i << " at " << p.transpose();
  }
}

TEST_F(ScanFixture, GlassGivesNoReturns) {
  std::size_t on_pane = 0, on_east_wall = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = world_point(i);
    if (std::abs(p.x() - 5.9) > 0.03) continue;
    const bool in_window = p.y() > 1.05 && p.y() < 2.95 && p.z() > 0.55 && p.z() < 1.95;
    (in_window ? on_pane : on_east_wall)++;
  }
  EXPECT_EQ(on_pane, 0u);
  EXPECT_GT(on_east_wall, 500u) << "the wall around the window does return";
}

TEST_F(ScanFixture, ColorsMatchTheTextureAtTheHit) {
  std::size_t checked = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = world_point(i);
    const formats::Rgb c = cloud.colors[i];
    const bool off_walls = p.x() > 0.15 && p.x() < 5.85 && p.y() > 0.15 && p.y() < 3.85;
    if (std::abs(p.z()) < 0.03 && off_walls) {  // floor: checker of 0.5 m squares over world (x, y)
      const double fx = p.x() / 0.5 - std::floor(p.x() / 0.5), fy = p.y() / 0.5 - std::floor(p.y() / 0.5);
      if (std::min({fx, 1 - fx, fy, 1 - fy}) < 0.1) continue;  // too close to an edge for the noisy point
      const bool even = ((static_cast<int>(std::floor(p.x() / 0.5)) + static_cast<int>(std::floor(p.y() / 0.5))) & 1) == 0;
      const formats::Rgb expected = even ? formats::Rgb{255, 0, 0} : formats::Rgb{0, 0, 255};
      ASSERT_EQ(c, expected) << "floor point " << p.transpose();
      ++checked;
    } else if (p.z() > 0.1 && !off_walls) {
      const formats::Rgb expected{200, 180, 160};
      ASSERT_EQ(c, expected) << "wall point " << p.transpose();
    }
  }
  EXPECT_GT(checked, 1000u);
}

TEST(ScannerSim, SameSeedSameCloudOtherSeedOtherNoise) {
  const World world = testing::box_room();
  const auto scene = scene_of(world);
  formats::Pose3 T = formats::Pose3::Identity();
  T.translation() = Eigen::Vector3d(3, 2, 1.5);
  ScannerConfig config;
  config.angular_step_deg = 2.0;
  const auto a = simulate_scan(scene, world.lighting, T, config, 5, 0);
  const auto b = simulate_scan(scene, world.lighting, T, config, 5, 0);
  const auto c = simulate_scan(scene, world.lighting, T, config, 6, 0);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.points, b.points);
  ASSERT_EQ(a.size(), c.size());
  EXPECT_NE(a.points, c.points);
}

TEST(ScannerSim, HallwayClassroomStaysUnmappedButCamerasSeeIntoIt) {
  auto world = load_world(std::filesystem::path(TEXGRID_SAMPLE_DATA) / "worlds" / "hallway.yaml");
  ASSERT_TRUE(world.ok()) << world.error().message;
  const auto scene = scene_of(*world);
  auto inside = [](const Eigen::Vector3f& p) { return p.x() > 2.9f && p.x() < 14.6f && p.y() > 2.9f && p.y() < 19.6f; };
  ScannerConfig config;
  config.angular_step_deg = 1.0;
  std::size_t points = 0;
  for (int s : {8, 9}) {  // the stations in front of the two glass doors
    formats::Pose3 T = formats::Pose3::Identity();
    T.translation() = Eigen::Vector3d(world->stations[s].position.x(), world->stations[s].position.y(), 1.5);
    const auto cloud = simulate_scan(scene, world->lighting, T, config, 1, s);
    points += cloud.size();
    for (const auto& p : cloud.points) ASSERT_FALSE(inside(p + T.translation().cast<float>())) << p.transpose();
  }
  EXPECT_GT(points, 20000u);
  // The camera in front of the southern glass door, facing it, sees the classroom.
  formats::CameraConfig cam;
  const auto rays = render::camera_rays(cam, formats::to_pose3({1.4, 7.9, 0.0}) * cam.T_base_camera());
  std::size_t seen_inside = 0;
  for (const auto& h : scene.cast(rays, {.coherent = true})) seen_inside += h.valid() && inside(h.position);
  EXPECT_GT(seen_inside, rays.size() / 4);
}

TEST(RobotSim, LabLoopNeverComesCloserThanTheRobotRadiusToAnObstacle) {
  auto world = load_world(std::filesystem::path(TEXGRID_SAMPLE_DATA) / "worlds" / "lab.yaml");
  ASSERT_TRUE(world.ok()) << world.error().message;
  RobotConfig config;
  const auto path = waypoint_path(world->waypoints, config);
  const auto obstacles = obstacle_footprints(*world);
  ASSERT_GT(path.size(), 500u);
  for (const formats::Pose2& p : path)
    for (const Footprint& f : obstacles)
      ASSERT_GE(distance_to(f, {p.x, p.y}), config.radius_m) << f.what << " at " << p.x << ", " << p.y;
  // Steps are bounded: nothing jumps across an obstacle between two path poses.
  for (std::size_t i = 1; i < path.size(); ++i) {
    EXPECT_LE(std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y), config.step_m + 1e-9);
    EXPECT_LE(std::abs(formats::wrap_angle(path[i].yaw - path[i - 1].yaw)), config.step_deg * M_PI / 180 + 1e-9);
  }
}

TEST(RobotSim, FramesEveryHalfMetreOrTwentyFiveDegrees) {
  const World world = testing::box_room();
  const auto scene = scene_of(world);
  RobotConfig config;
  config.camera = config.camera.resized(32, 24);
  const RobotRun run = simulate_robot(scene, world.lighting, world.waypoints, config, 3);
  ASSERT_EQ(run.log.scans.size(), run.images.size());
  ASSERT_EQ(run.log.groundtruth.size(), run.images.size());
  // Loop of 3.5 + 2 + 3.5 + 2 = 11 m and 4 x 90 deg: about 22 travel frames + 4 x 3 turn frames + start.
  EXPECT_GE(run.log.scans.size(), 30u);
  EXPECT_LE(run.log.scans.size(), 40u);
  for (std::size_t i = 1; i < run.log.groundtruth.size(); ++i) {
    const auto a = formats::to_pose2(run.log.groundtruth[i - 1].pose), b = formats::to_pose2(run.log.groundtruth[i].pose);
    const double moved = std::hypot(b.x - a.x, b.y - a.y), turned = std::abs(formats::wrap_angle(b.yaw - a.yaw));
    EXPECT_TRUE(moved >= 0.5 - 1e-6 || turned >= 25.0 * M_PI / 180 - 1e-6) << i;
    EXPECT_LE(moved, 0.5 + 1e-6);
  }
  EXPECT_EQ(run.images[0].cols, 32);
}

TEST(MotionNoise, OdometryErrorGrowsWithDistanceAsConfigured) {
  // A straight 8 m drive in 5 cm steps: the along-track error is a sum of independent steps,
  // variance = L * step * sigma_dd^2, so it grows linearly with the distance L.
  std::vector<formats::Pose2> truth;
  for (int i = 0; i <= 160; ++i) truth.push_back({0.05 * i, 0.0, 0.0});
  MotionNoise noise;
  noise.sigma_dd = 0.1;
  noise.sigma_td = 0.0;  // keep the heading exact so along-track error is x error
  std::mt19937_64 rng(9);
  double var2 = 0.0, var8 = 0.0, cross8 = 0.0;
  const int runs = 2000;
  for (int r = 0; r < runs; ++r) {
    const auto odo = simulate_odometry(truth, noise, rng);
    var2 += std::pow(odo[40].x - truth[40].x, 2);
    var8 += std::pow(odo[160].x - truth[160].x, 2);
    cross8 += std::pow(odo[160].y - truth[160].y, 2);
  }
  var2 /= runs;
  var8 /= runs;
  cross8 /= runs;
  EXPECT_NEAR(var2, 2.0 * 0.05 * 0.01, 0.15 * 0.001);
  EXPECT_NEAR(var8, 8.0 * 0.05 * 0.01, 0.15 * 0.004);
  EXPECT_NEAR(cross8, 8.0 * 0.05 * noise.sigma_cd * noise.sigma_cd, 0.15 * 8.0 * 0.05 * 0.0009);
  // Without noise the odometry is the truth.
  const auto exact = simulate_odometry(truth, MotionNoise{0, 0, 0, 0, 0, 0}, rng);
  EXPECT_NEAR(exact.back().x, 8.0, 1e-9);
}

}  // namespace
}  // namespace texgrid::sim
