// The particle filter on a synthetic asymmetric map with a simulated laser: tracking, global
// localization, recovery, determinism, lineage.
#include <gtest/gtest.h>

#include <algorithm>

#include "localize/core/localization_run.hpp"
#include "localize/eval/eval.hpp"
#include "localize/laser/laser_models.hpp"
#include "testing/localize_fixtures.hpp"

namespace texgrid::localize {
namespace {

struct World {
  formats::Grid2D map = fixtures::make_world();
  formats::RobotLog log = fixtures::make_run(map, 21);
  formats::Pose2 start() const { return formats::to_pose2(log.groundtruth.front().pose); }
};

const World& world() {
  static const World w;
  return w;
}


TrajectoryErrors errors(const formats::Trajectory& estimate) {
  auto e = compare_trajectories(estimate, world().log.groundtruth);
  EXPECT_TRUE(e.ok());
  return e.ok() ? *e : TrajectoryErrors{};
}

LocalizationResult track(const SensorModel& sensor, std::size_t particles, std::uint64_t seed = 1) {
  LocalizerConfig config;
  config.filter.particles = {.initial = particles, .min = std::min<std::size_t>(particles, 100),
                             .max = std::max<std::size_t>(particles, 500)};
  return run_localization(world().log, world().map, EliazarParrMotionModel(), sensor, config, world().start(), seed);
}

TEST(ParticleFilter, TracksWithTheLikelihoodField) {
  const LikelihoodFieldModel model(world().map);
  const auto result = track(model, 100);
  const auto best = errors(result.best), mean = errors(result.mean), odom = errors(result.dead_reckoning);
  EXPECT_LE(mean.mean_xy, 0.10);
  EXPECT_LE(mean.max_xy, 0.30);
  EXPECT_LE(best.mean_xy, 0.10);
  EXPECT_GT(odom.max_xy, 0.5) << "the odometry noise must make the test meaningful";
  EXPECT_GT(result.steps.size(), 40u);
}

TEST(ParticleFilter, TracksWithTwelveParticles) {
  const LikelihoodFieldModel model(world().map);
  LocalizerConfig config;
  config.filter.particles.initial = 12;
  config.filter.kld.enabled = false;
  const auto result = run_localization(world().log, world().map, EliazarParrMotionModel(), model, config, world().start(), 3);
  EXPECT_LE(errors(result.mean).mean_xy, 0.15);
  for (std::size_t i = 1; i < result.steps.size(); ++i) EXPECT_EQ(result.steps[i].stats.particles_after, 12u);
}

TEST(ParticleFilter, TracksWithBeamAndPropagationModels) {
  const BeamModel beam(world().map);
  const PropagationModel propagation(world().map);
  EXPECT_LE(errors(track(beam, 100).mean).mean_xy, 0.10);
  EXPECT_LE(errors(track(propagation, 100).mean).mean_xy, 0.10);
}

TEST(ParticleFilter, TracksWithTheOdometryModel) {
  const LikelihoodFieldModel model(world().map);
  LocalizerConfig config;
  config.filter.particles = {.initial = 200, .max = ParticleCount::kDefaultMax};
  const auto result = run_localization(world().log, world().map, OdometryMotionModel(), model, config, world().start(), 4);
  EXPECT_LE(errors(result.mean).mean_xy, 0.10);
}

TEST(ParticleFilter, GlobalLocalizationConverges) {
  const LikelihoodFieldModel model(world().map);
  LocalizerConfig config;
  config.global = true;
  config.filter.particles.initial = 5000;
  const auto result = run_localization(world().log, world().map, EliazarParrMotionModel(), model, config, {}, 5);
  ASSERT_TRUE(result.convergence_step.has_value());
  EXPECT_LE(*result.convergence_step, 25u);
  EXPECT_TRUE(result.stays_converged);
  // KLD shrinks the set once the belief is concentrated.
  EXPECT_LT(result.steps.back().stats.particles_after, 1000u);
  // The tail of the run is accurate, and so is the best particle's ancestry after convergence.
  formats::Trajectory tail(result.mean.begin() + long(*result.convergence_step) + 5, result.mean.end());
  EXPECT_LE(errors(tail).mean_xy, 0.15);
}

/// The run, then the robot carried back to the start (odometry does not see it) and the run again.
formats::RobotLog kidnapped_run(std::size_t before) {
  const auto& run = world().log;
  formats::RobotLog log;
  for (std::size_t i = 0; i < before; ++i) {
    log.scans.push_back(run.scans[i]);
    log.groundtruth.push_back(run.groundtruth[i]);
  }
  const double t0 = log.scans.back().t + 0.1;
  const auto odom0 = log.scans.back().robot_pose;
  for (const auto& scan : run.scans) {
    auto s = scan;
    s.t += t0;
    s.robot_pose = formats::compose(odom0, formats::between(scan.robot_pose, run.scans.front().robot_pose));
    s.laser_pose = formats::compose(s.robot_pose, {0.1, 0.0, 0.0});
    log.scans.push_back(s);
  }
  for (const auto& p : run.groundtruth) log.groundtruth.push_back({p.t + t0, p.pose});
  return log;
}

TEST(ParticleFilter, RecoversFromKidnapping) {
  const LikelihoodFieldModel model(world().map);
  const auto log = kidnapped_run(150);
  LocalizerConfig config;
  config.filter.particles = {.initial = 500, .max = ParticleCount::kDefaultMax};
  const auto result = run_localization(log, world().map, EliazarParrMotionModel(), model, config, world().start(), 6);
  std::size_t injected_before = 0, injected_after = 0;
  for (const auto& s : result.steps) (s.t < log.scans[150].t ? injected_before : injected_after) += s.stats.injected;
  EXPECT_GT(injected_after, 100u);
  formats::Trajectory tail(result.mean.end() - 10, result.mean.end());
  auto e = compare_trajectories(tail, log.groundtruth);
  ASSERT_TRUE(e.ok());
  EXPECT_LE(e->mean_xy, 0.2);
  // Without recovery the filter stays lost.
  config.filter.recovery.enabled = false;
  const auto lost = run_localization(log, world().map, EliazarParrMotionModel(), model, config, world().start(), 6);
  formats::Trajectory lost_tail(lost.mean.end() - 10, lost.mean.end());
  EXPECT_GT(compare_trajectories(lost_tail, log.groundtruth)->mean_xy, 0.5);
}

TEST(ParticleFilter, MotionWideningFollowsTheFitDrop) {
  // Off by default: no update widens. On: the kidnapping's drop in fit widens the motion noise.
  const LikelihoodFieldModel model(world().map);
  const auto log = kidnapped_run(150);
  LocalizerConfig config;
  config.filter.particles = {.initial = 500, .max = ParticleCount::kDefaultMax};
  const auto plain = run_localization(log, world().map, EliazarParrMotionModel(), model, config, world().start(), 6);
  for (const auto& s : plain.steps) EXPECT_EQ(s.stats.motion_scale, 1.0);
  config.filter.widening.enabled = true;
  const auto widened = run_localization(log, world().map, EliazarParrMotionModel(), model, config, world().start(), 6);
  double largest_before = 1.0, largest_after = 1.0;
  for (const auto& s : widened.steps) {
    EXPECT_GE(s.stats.motion_scale, 1.0);
    EXPECT_LE(s.stats.motion_scale, config.filter.widening.max_scale);
    auto& largest = s.t >= log.scans[150].t ? largest_after : largest_before;
    largest = std::max(largest, s.stats.motion_scale);
  }
  std::cout << "largest motion-noise scale before the kidnapping " << largest_before << ", after " << largest_after << "\n";
  EXPECT_GT(largest_after, 1.2);
  EXPECT_GT(largest_after, largest_before);
  // Against the running-mean fit: the kidnapping widens as well, and the scale stays in bounds.
  config.filter.widening.running_mean = true;
  const auto running = run_localization(log, world().map, EliazarParrMotionModel(), model, config, world().start(), 6);
  double largest_running = 1.0;
  bool differs = false;
  for (std::size_t k = 0; k < running.steps.size(); ++k) {
    const double scale = running.steps[k].stats.motion_scale;
    EXPECT_GE(scale, 1.0);
    EXPECT_LE(scale, config.filter.widening.max_scale);
    if (running.steps[k].t >= log.scans[150].t) largest_running = std::max(largest_running, scale);
    if (k < widened.steps.size() && scale != widened.steps[k].stats.motion_scale) differs = true;
  }
  std::cout << "running mean: largest scale after the kidnapping " << largest_running << "\n";
  EXPECT_GT(largest_running, 1.2);
  EXPECT_TRUE(differs) << "the running mean is a different slow average";
}

TEST(ParticleFilter, SameSeedSameResult) {
  const LikelihoodFieldModel model(world().map);
  const auto a = track(model, 300, 9), b = track(model, 300, 9), c = track(model, 300, 10);
  ASSERT_EQ(a.mean.size(), b.mean.size());
  for (std::size_t i = 0; i < a.mean.size(); ++i) {
    EXPECT_EQ(a.mean[i].pose.translation(), b.mean[i].pose.translation());
    EXPECT_EQ(a.best[i].pose.translation(), b.best[i].pose.translation());
    EXPECT_EQ(a.steps[i].stats.particles_after, b.steps[i].stats.particles_after);
  }
  EXPECT_NE(a.mean.back().pose.translation(), c.mean.back().pose.translation());
}

TEST(ParticleFilter, LineageIsAContinuousPath) {
  const LikelihoodFieldModel model(world().map);
  const auto result = track(model, 200);
  ASSERT_EQ(result.best.size(), result.steps.size());
  // Consecutive ancestors are one motion apart (<= 0.2 m travel + noise), never a jump.
  for (std::size_t i = 1; i < result.best.size(); ++i) {
    EXPECT_LT((result.best[i].pose.translation() - result.best[i - 1].pose.translation()).norm(), 0.6);
  }
  EXPECT_LE(errors(result.best).max_xy, 0.3);
}

TEST(ParticleFilter, NeffAndGating) {
  const LikelihoodFieldModel model(world().map);
  const auto result = track(model, 300);
  for (std::size_t i = 1; i < result.steps.size(); ++i) {
    const auto& s = result.steps[i];
    EXPECT_GT(s.stats.n_eff, 0.99);
    EXPECT_LE(s.stats.n_eff, double(s.stats.particles_weighted) + 1e-6);
    const auto d = formats::between(s.odometry, result.steps[i - 1].odometry);
    EXPECT_TRUE(std::hypot(d.x, d.y) >= 0.2 - 1e-9 || std::abs(d.yaw) >= 0.5 - 1e-9);
  }
  EXPECT_GT(result.scans_skipped, 0u);
}

}  // namespace
}  // namespace texgrid::localize
