// Real buildings (CARMEN logs with SLAM-corrected poses, ../shared/data): a map rasterized from the
// log, then tracking with the same scans and degraded odometry; error against the corrected poses.
#include <gtest/gtest.h>

#include <filesystem>

#include "formats/robot_log.hpp"
#include "localize/core/eval.hpp"
#include "localize/core/laser_models.hpp"
#include "localize/core/localization_run.hpp"
#include "localize/core/log_map.hpp"
#include "localize/core/odometry_noise.hpp"

namespace texgrid::localize {
namespace {

namespace fs = std::filesystem;

struct Building {
  const char* file;
  std::size_t scans;  ///< first N scans: seconds, not minutes
};

class CarmenBuilding : public ::testing::TestWithParam<Building> {};

TEST_P(CarmenBuilding, TracksWithDegradedOdometry) {
  const fs::path path = fs::path(TEXGRID_SHARED_DATA) / "real/carmen_corrected" / GetParam().file;
  if (!fs::exists(path)) GTEST_SKIP() << path << " absent";
  auto read = formats::read_robot_log(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  auto log = std::move(read.value());
  log.scans.resize(std::min(log.scans.size(), GetParam().scans));
  ASSERT_GT(log.scans.size(), 50u);
  ensure_increasing_timestamps(log);  // CSAIL's repeat
  // The corrected poses are the reference; the map is built from them.
  formats::Trajectory reference;
  for (const auto& s : log.scans) reference.push_back({s.t, formats::to_pose3(s.robot_pose)});
  LogMapConfig map_config;
  map_config.max_range = 20.0;
  const auto map = map_from_log(log, map_config);
  ASSERT_TRUE(map.ok()) << map.error().message;

  degrade_scan_odometry(log, OdometryNoiseConfig{}, 17);
  LaserModelConfig laser;
  laser.max_range = 20.0;
  const LikelihoodFieldModel model(*map, laser);
  LocalizerConfig config;
  config.particles = 300;
  config.filter.kld.max_particles = 1000;
  const auto start = formats::to_pose2(reference.front().pose);
  const auto result = run_localization(log, *map, EliazarParrMotionModel(), model, config, start, 3);
  const auto best = compare_trajectories(result.best, reference);
  const auto mean = compare_trajectories(result.mean, reference);
  const auto odom = compare_trajectories(result.dead_reckoning, reference);
  ASSERT_TRUE(best.ok() && mean.ok() && odom.ok());
  RecordProperty("updates", int(result.steps.size() - 1));
  std::cout << GetParam().file << ": " << result.steps.size() - 1 << " updates, mean " << mean->mean_xy << " m (max "
            << mean->max_xy << "), best " << best->mean_xy << " m, dead reckoning " << odom->mean_xy << " m (max "
            << odom->max_xy << ")\n";
  EXPECT_GT(result.steps.size(), 20u);
  EXPECT_GT(odom->max_xy, 0.5) << "the degraded odometry must drift for the test to mean anything";
  EXPECT_LE(mean->mean_xy, 0.15);
  EXPECT_LE(mean->max_xy, 0.5);
  EXPECT_LE(best->mean_xy, 0.15);
}

INSTANTIATE_TEST_SUITE_P(Real, CarmenBuilding,
                         ::testing::Values(Building{"aces-corrected.log.gz", 250}, Building{"csail-corrected.log.gz", 250},
                                           Building{"freiburg-101-corrected.log.gz", 200}),
                         [](const auto& p) { return std::string(p.param.file).substr(0, std::string(p.param.file).find('-')) + std::to_string(p.index); });

}  // namespace
}  // namespace texgrid::localize
