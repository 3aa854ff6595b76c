// Real buildings (CARMEN logs with SLAM-corrected poses, ../shared/data): an independent map from
// every other scan, the other scans tracked in it with odometry degraded at the "realistic" level
// (per-step heading bias and noise, wheel-slip bursts: a structure neither motion model has);
// error against the corrected poses. Default filter settings, no tuning per building. The target
// (mean <= 0.15 m, max <= 0.5 m) is asserted in all five on seed 17, which the defaults were not
// tuned on (docs/experiments.md: over seeds 2-6 it holds but for one ACES update on seed 5).
#include <gtest/gtest.h>

#include <algorithm>

#include "localize/core/localization_run.hpp"
#include "localize/core/motion_em.hpp"
#include "localize/core/odometry_degradation.hpp"
#include "localize/eval/eval.hpp"
#include "localize/laser/laser_models.hpp"
#include "localize/laser/log_map.hpp"
#include "testing/carmen_fixtures.hpp"

namespace texgrid::localize {
namespace {

namespace cf = carmen_fixtures;

TEST(LogSplit, AlternateScansGoToTheMapAndTheTrack) {
  formats::RobotLog log;
  for (int i = 0; i < 7; ++i) {
    formats::LaserScan s;
    s.t = i;
    log.scans.push_back(s);
  }
  const auto split = split_log(log);
  ASSERT_EQ(split.map.scans.size(), 4u);
  ASSERT_EQ(split.track.scans.size(), 3u);
  EXPECT_EQ(split.map.scans[1].t, 2.0);
  EXPECT_EQ(split.track.scans[0].t, 1.0);
  EXPECT_EQ(split.track.scans[2].t, 5.0);
}

struct Building {
  const char* file;
  std::size_t scans;  ///< first N scans after thinning (0: all)
};

class CarmenBuilding : public ::testing::TestWithParam<Building> {};

TEST_P(CarmenBuilding, TracksInAnIndependentMapWithRealisticOdometry) {
  const auto c = cf::load_case(GetParam().file, GetParam().scans, "realistic", 17);
  if (!c) GTEST_SKIP() << cf::building_path(GetParam().file) << " absent";
  ASSERT_GT(c->track.scans.size(), 50u);
  LaserModelConfig laser;
  laser.max_range = cf::kMaxRange;
  const LikelihoodFieldModel model(c->map, laser);
  const LocalizerConfig config;  // defaults
  const auto result =
      run_localization(c->track, c->map, EliazarParrMotionModel(config.motion.eliazar_parr), model, config, c->start(), 3);
  const auto mean = compare_trajectories(result.mean, c->reference);
  const auto odom = compare_trajectories(result.dead_reckoning, c->reference);
  ASSERT_TRUE(mean.ok() && odom.ok());
  RecordProperty("updates", int(result.steps.size() - 1));
  std::cout << GetParam().file << ": " << result.steps.size() - 1 << " updates, mean " << mean->mean_xy << " m (max "
            << mean->max_xy << "), dead reckoning " << odom->mean_xy << " m (max " << odom->max_xy << ")\n";
  EXPECT_GT(result.steps.size(), 50u);
  EXPECT_GT(odom->max_xy, 2.0) << "the degraded odometry must drift for the test to mean anything";
  EXPECT_LT(mean->mean_xy, 0.1 * odom->mean_xy) << "the filter must beat dead reckoning by far";
  EXPECT_LE(mean->mean_xy, 0.15);
  EXPECT_LE(mean->max_xy, 0.5);
}

TEST(CarmenMotionEm, LearnsFromAcesWithoutReferenceAndTracksAnotherDraw) {
  // EM on the realistic degradation drawn with seed 17 (no reference poses), then tracking on the
  // one drawn with seed 18 with the learned model: still within the target, and the odometry is
  // more likely under the learned model than under the first M-step.
  const auto learn = cf::load_case("aces-corrected.log.gz", 0, "realistic", 17);
  if (!learn) GTEST_SKIP() << "aces-corrected.log.gz absent";
  const auto measure = cf::load_case("aces-corrected.log.gz", 0, "realistic", 18);
  LaserModelConfig laser;
  laser.max_range = cf::kMaxRange;
  const LikelihoodFieldModel model(learn->map, laser);
  // EM's E-step weighs with the scan's likelihood (as calibrate-motion does); tracking with the default.
  const LikelihoodFieldModel em_model(learn->map, em_laser_config(laser, learn->map.resolution));
  const LocalizerConfig defaults;
  const auto em = calibrate_motion_em("eliazar-parr", learn->track, learn->map, em_model, defaults, learn->start(), 3);
  ASSERT_TRUE(em.ok()) << em.error().message;
  for (const auto& [name, value] : em->fit.parameters) std::cout << "  " << name << " " << value << "\n";
  std::cout << em->iterations.size() << " EM iterations, converged " << em->converged << "\n";
  EXPECT_GT(em->iterations.back().log_likelihood, em->iterations.front().log_likelihood);
  LocalizerConfig learned = defaults;
  learned.motion = em->fit.config;
  const auto run = run_localization(measure->track, measure->map, EliazarParrMotionModel(learned.motion.eliazar_parr),
                                    model, learned, measure->start(), 3);
  const auto errors = compare_trajectories(run.mean, measure->reference);
  ASSERT_TRUE(errors.ok());
  std::cout << "learned model on seed 18: mean " << errors->mean_xy << " m, max " << errors->max_xy << " m\n";
  EXPECT_LE(errors->mean_xy, 0.15);
}

struct GlobalCase {
  const char* file;
  bool converges;  ///< within 10 updates (LocalizerConfig::converged_*: the estimate within 0.5 m of the truth)
  bool stays;      ///< ... and at every update after (docs/experiments.md: where this holds)
};

class CarmenGlobal : public ::testing::TestWithParam<GlobalCase> {};

TEST_P(CarmenGlobal, ConvergesFromAUniformStart) {
  const auto c = cf::load_case(GetParam().file, 0, "realistic", 17);
  if (!c) GTEST_SKIP() << cf::building_path(GetParam().file) << " absent";
  LaserModelConfig laser;
  laser.max_range = cf::kMaxRange;
  const LikelihoodFieldModel model(c->map, laser);
  LocalizerConfig config;
  config.global = true;
  const auto result =
      run_localization(c->track, c->map, EliazarParrMotionModel(config.motion.eliazar_parr), model, config, {}, 3);
  const auto errors = compare_trajectories(result.mean, c->reference);
  ASSERT_TRUE(errors.ok());
  std::cout << GetParam().file << ": converged at update "
            << (result.convergence_step ? std::to_string(*result.convergence_step) : std::string("never")) << ", stays "
            << result.stays_converged << ", mean " << errors->mean_xy << " m, final " << errors->final_xy << " m\n";
  ASSERT_TRUE(result.convergence_step.has_value());
  if (GetParam().converges) {
    EXPECT_LE(*result.convergence_step, 10u);
  }
  if (GetParam().stays) {
    EXPECT_TRUE(result.stays_converged);
  }
  EXPECT_LE(errors->final_xy, 0.5) << "global localization must end at the robot";
}

INSTANTIATE_TEST_SUITE_P(Real, CarmenGlobal,
                         ::testing::Values(GlobalCase{"aces-corrected.log.gz", true, true},
                                           GlobalCase{"csail-corrected.log.gz", true, true},
                                           GlobalCase{"freiburg-079-corrected.log.gz", true, true},
                                           GlobalCase{"freiburg-101-corrected.log.gz", true, true},
                                           GlobalCase{"orebro-corrected.log.gz", true, true}),
                         [](const auto& p) {
                           std::string name = cf::building_name(p.param.file);
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

INSTANTIATE_TEST_SUITE_P(Real, CarmenBuilding,
                         ::testing::Values(Building{"aces-corrected.log.gz", 0},
                                           Building{"csail-corrected.log.gz", 0},
                                           Building{"freiburg-079-corrected.log.gz", 0},
                                           Building{"freiburg-101-corrected.log.gz", 0},
                                           Building{"orebro-corrected.log.gz", 0}),
                         [](const auto& p) {
                           std::string name = cf::building_name(p.param.file);
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace texgrid::localize
