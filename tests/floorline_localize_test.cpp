// Issue 9's tracking target on a simulated lab run: 100 particles, the floorline sensor model on a
// floor map drawn from the world's walls and furniture footprints, odometry degraded.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <optional>

#include "localize/core/localization_run.hpp"
#include "localize/core/motion_model.hpp"
#include "localize/core/odometry_noise.hpp"
#include "localize/eval/eval.hpp"
#include "localize/floorline/floorline_sensor_model.hpp"
#include "sim/robot_sim.hpp"
#include "sim/world_mesh.hpp"
#include "sim/world_yaml.hpp"

namespace texgrid::localize {
namespace {

// Marks every cell whose centre lies inside the rectangle (centre c, half sizes h, yaw).
void fill_rect(formats::Grid2D& g, const Eigen::Vector2d& c, const Eigen::Vector2d& h, double yaw) {
  const Eigen::Rotation2Dd R(yaw);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Eigen::Vector2d local = R.inverse() * (g.cell_center(x, y) - c);
      if (std::abs(local.x()) <= h.x() && std::abs(local.y()) <= h.y()) g.at(x, y) = formats::Cell::kOccupied;
    }
  }
}

formats::Grid2D world_map(const sim::World& world) {
  formats::Grid2D g;
  g.resolution = 0.05;
  g.origin = {-1.0, -1.0};
  g.width = 280;
  g.height = 340;  // 14 x 17 m around the 12 x 15 m lab
  g.cells.assign(static_cast<std::size_t>(g.width * g.height), formats::Cell::kFree);
  for (const auto& w : world.walls) {
    const Eigen::Vector2d d = w.to - w.from;
    fill_rect(g, 0.5 * (w.from + w.to), {0.5 * d.norm(), std::max(0.5 * w.thickness_m, 0.03)},
              std::atan2(d.y(), d.x()));
  }
  for (const auto& f : world.furniture)
    fill_rect(g, f.center, 0.5 * f.size.head<2>(), f.yaw_deg * M_PI / 180.0);
  return g;
}

// A simulated robot run through the lab world, and the floor map of that world.
struct LabRun {
  sim::RobotRun run;
  formats::Grid2D map;
};

std::optional<LabRun> simulate_lab(const sim::RobotConfig& robot, std::uint64_t seed) {
  auto world = sim::load_world(std::string(TEXGRID_SAMPLE_DATA) + "/worlds/lab.yaml");
  EXPECT_TRUE(world.ok()) << world.error().message;
  if (!world.ok()) return std::nullopt;
  auto scene = render::TriangleScene::build(sim::build_world_mesh(*world), world->materials);
  EXPECT_TRUE(scene.ok()) << scene.error().message;
  if (!scene.ok()) return std::nullopt;
  return LabRun{sim::simulate_robot(*scene, world->lighting, world->waypoints, robot, seed), world_map(*world)};
}

// The run's camera images by time stamp, as the floorline model asks for them.
auto images_of(const sim::RobotRun& run) {
  return [&run](const formats::CameraFrame& frame, const formats::RobotLog*) {
    for (std::size_t i = 0; i < run.log.images.size(); ++i)
      if (run.log.images[i].t == frame.t) return run.images[i];
    return cv::Mat();
  };
}

TEST(FloorlineLocalize, TracksTheLabWith100Particles) {
  sim::RobotConfig robot;
  robot.max_frames = 30;
  auto lab = simulate_lab(robot, 11);
  ASSERT_TRUE(lab.has_value());
  formats::RobotLog& log = lab->run.log;
  const auto& map = lab->map;
  ASSERT_FALSE(log.groundtruth.empty());
  degrade_scan_odometry(log, {}, 5);
  const FloorlineSensorModel sensor(map, {}, images_of(lab->run));
  LocalizerConfig config;
  config.filter.particles = {.initial = 100, .min = 100, .max = 100};
  const auto initial = pose_at(log.groundtruth, log.scans.front().t, 0.5);
  ASSERT_TRUE(initial.has_value());
  const auto result = run_localization(log, map, EliazarParrMotionModel{}, sensor, config, *initial, 3);
  const auto best = compare_trajectories(result.best, log.groundtruth);
  const auto dead = compare_trajectories(result.dead_reckoning, log.groundtruth);
  ASSERT_TRUE(best.ok() && dead.ok());
  std::cout << "floorline: mean " << best->mean_xy << " m, max " << best->max_xy << " m; dead reckoning: mean "
            << dead->mean_xy << " m, max " << dead->max_xy << " m; updates " << result.scans_used << "\n";
  EXPECT_GT(result.scans_used, 10u);
  EXPECT_LE(best->mean_xy, 0.25);  // the target
  EXPECT_LE(best->max_xy, 0.6);
  EXPECT_LT(best->mean_xy, 0.5 * dead->mean_xy);  // the camera, not the odometry, keeps it on track
}

// The whole lab loop (96 images) at the model's default likelihood scale: every filter seed beats
// dead reckoning and none is lost. Robot seed 4 and filter seeds 4-6: the scale was chosen on
// simulator and filter seeds 1-3 (on the demo's built maps, where the old 0.1 lost runs; on this
// true floor plan it did not).
TEST(FloorlineLocalize, KeepsTheWholeLabLoopAtTheDefaultScale) {
  const auto lab = simulate_lab(sim::RobotConfig{}, 4);
  ASSERT_TRUE(lab.has_value());
  const formats::RobotLog& log = lab->run.log;
  const auto& map = lab->map;
  ASSERT_GE(log.images.size(), 80u);
  const FloorlineSensorModel sensor(map, {}, images_of(lab->run));
  LocalizerConfig config;
  config.filter.particles = {.initial = 100, .min = 100, .max = 100};
  const auto initial = pose_at(log.groundtruth, log.scans.front().t, 0.5);
  ASSERT_TRUE(initial.has_value());
  for (const std::uint64_t seed : {4u, 5u, 6u}) {
    const auto result = run_localization(log, map, EliazarParrMotionModel{}, sensor, config, *initial, seed);
    const auto best = compare_trajectories(result.best, log.groundtruth);
    const auto dead = compare_trajectories(result.dead_reckoning, log.groundtruth);
    ASSERT_TRUE(best.ok() && dead.ok());
    std::cout << "seed " << seed << ": floorline mean " << best->mean_xy << " m, max " << best->max_xy
              << " m; dead reckoning mean " << dead->mean_xy << " m, max " << dead->max_xy << " m\n";
    EXPECT_GT(result.scans_used, 60u);
    EXPECT_LT(best->mean_xy, dead->mean_xy) << "seed " << seed;
    EXPECT_LT(best->max_xy, 1.0) << "seed " << seed;  // a lost run ends metres away
  }
}

}  // namespace
}  // namespace texgrid::localize
