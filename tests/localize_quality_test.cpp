// Reference-free run quality: particle spread, "converged and stays", odometry agreement, scan
// fit, and the whole assessment on simulated runs whose ground truth is withheld from it.
#include <gtest/gtest.h>

#include "localize/core/localization_run.hpp"
#include "localize/eval/eval.hpp"
#include "localize/eval/run_quality.hpp"
#include "localize/laser/laser_models.hpp"
#include "testing/localize_fixtures.hpp"

namespace texgrid::localize {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(ParticleSpread, RadiusHeadingAndWeights) {
  const formats::Pose2 c{2.0, 3.0, 0.5};
  std::vector<formats::Pose2> poses = {{2.3, 3.0, 0.5}, {1.7, 3.0, 0.5}, {2.0, 3.3, 0.5}, {2.0, 2.7, 0.5}};
  std::vector<double> w(4, 2.5);  // not normalized
  auto s = particle_spread(poses, w, c, 0.5, 10 * kDeg);
  EXPECT_NEAR(s.xy, 0.3, 1e-9);
  EXPECT_NEAR(s.yaw, 0.0, 1e-6);
  EXPECT_NEAR(s.weight_near, 1.0, 1e-12);
  // A heavy particle 2 m away, and one near in position but turned 15 degrees.
  poses.push_back({4.0, 3.0, 0.5}), w.push_back(10.0);
  poses.push_back({2.0, 3.0, 0.5 + 15 * kDeg}), w.push_back(10.0);
  s = particle_spread(poses, w, c, 0.5, 10 * kDeg);
  EXPECT_NEAR(s.weight_near, 10.0 / 30.0, 1e-12);
  EXPECT_GT(s.xy, 1.0);
  EXPECT_GT(s.yaw, 5 * kDeg);
  // Headings across +-pi are close (circular statistics).
  s = particle_spread(std::vector<formats::Pose2>{{0, 0, M_PI - 0.01}, {0, 0, -M_PI + 0.01}}, std::vector<double>{1, 1},
                      {0, 0, M_PI}, 0.5, 10 * kDeg);
  EXPECT_LT(s.yaw, 0.02);
  EXPECT_NEAR(s.weight_near, 1.0, 1e-12);
  s = particle_spread({}, {}, c, 0.5, 0.1);
  EXPECT_EQ(s.xy, 0.0);
  EXPECT_EQ(s.weight_near, 0.0);
}

TEST(RunQuality, FirstIndexStayingAbove) {
  const std::vector<double> v = {0.1, 0.97, 0.5, 0.96, 0.99};
  EXPECT_EQ(first_index_staying_above(v, 0.95), 3u);
  EXPECT_EQ(first_index_staying_above(v, 0.05), 0u);
  EXPECT_FALSE(first_index_staying_above(std::vector<double>{0.99, 0.2}, 0.95).has_value());
  EXPECT_FALSE(first_index_staying_above(std::vector<double>{}, 0.95).has_value());
}

TEST(RunQuality, OdometryAgreementIsFrameFree) {
  // The same 0.4 m / 10 degree step in two frames agrees; a 1 m sideways or 30 degree extra does not.
  const formats::Pose2 step{0.4, 0.0, 10 * kDeg};
  const formats::Pose2 odo0{-3.0, 5.0, 0.7}, est0{1.0, 1.0, -1.2};
  auto a = odometry_agreement(odo0, formats::compose(odo0, step), est0, formats::compose(est0, step));
  EXPECT_LT(a.translation, 1e-9);
  EXPECT_LT(a.rotation, 1e-9);
  EXPECT_FALSE(a.jump);
  a = odometry_agreement(odo0, formats::compose(odo0, step), est0, formats::compose(est0, {0.4, 1.0, 10 * kDeg}));
  EXPECT_NEAR(a.translation, 1.0, 1e-9);
  EXPECT_TRUE(a.jump);
  a = odometry_agreement(odo0, formats::compose(odo0, step), est0, formats::compose(est0, {0.4, 0.0, 40 * kDeg}));
  EXPECT_NEAR(a.rotation, 30 * kDeg, 1e-9);
  EXPECT_TRUE(a.jump);
}

TEST(ScanFitter, TruePoseFitsAndOffsetPosesDoNot) {
  const auto map = fixtures::make_world();
  std::mt19937_64 rng(3);
  const formats::Pose2 pose{3.5, 3.0, 0.3};
  const auto scan = fixtures::simulate_scan(map, pose, 0.0, rng);
  const ScanFitter fitter(map, LaserModelConfig{});
  EXPECT_DOUBLE_EQ(fitter.fit_distance(), 0.4);
  const auto at_truth = fitter.fit(scan, pose);
  EXPECT_GT(at_truth.endpoints, 150u);  // every beam, not the filter's 60
  EXPECT_GT(at_truth.fraction, 0.97);
  EXPECT_LT(at_truth.mean_distance, 0.05);
  const auto shifted = fitter.fit(scan, {pose.x + 0.8, pose.y - 0.5, pose.yaw});
  const auto turned = fitter.fit(scan, {pose.x, pose.y, pose.yaw + 20 * kDeg});
  for (const auto& off : {shifted, turned}) {
    EXPECT_LT(off.fraction, 0.8);
    EXPECT_GT(off.mean_distance, 4 * at_truth.mean_distance);
  }
  // Far off the map: nothing fits.
  EXPECT_EQ(fitter.fit(scan, {100.0, 100.0, 0.0}).fraction, 0.0);
}

struct World {
  formats::Grid2D map = fixtures::make_world();
  formats::RobotLog log = fixtures::make_run(map, 21);
  formats::RobotLog withheld = [this] {  // what the assessment sees: no ground truth
    auto l = log;
    l.groundtruth.clear();
    return l;
  }();
  formats::Pose2 start() const { return formats::to_pose2(log.groundtruth.front().pose); }
};

const World& world() {
  static const World w;
  return w;
}

TEST(RunQuality, TrackingRunConvergesFitsAndAgreesWithOdometry) {
  const auto& w = world();
  const LikelihoodFieldModel model(w.map);
  LocalizerConfig config;
  config.filter.particles = {.initial = 300, .max = ParticleCount::kDefaultMax};
  const auto run = run_localization(w.withheld, w.map, EliazarParrMotionModel(), model, config, w.start(), 2);
  const ScanFitter fitter(w.map, LaserModelConfig{});
  const auto q = assess_run(run, w.withheld, &fitter);
  ASSERT_EQ(q.updates.size(), run.steps.size() - 1);
  ASSERT_TRUE(q.converged_update.has_value());
  EXPECT_LE(*q.converged_update, 3u);
  EXPECT_EQ(q.scans_fitted, q.updates.size());
  EXPECT_GT(q.mean_fit, 0.9);
  EXPECT_TRUE(q.jumps.empty());
  // The trivial baseline: the same scans at the dead-reckoning poses fit worse.
  double odometry_fit = 0.0;
  for (std::size_t k = 1; k < run.steps.size(); ++k) {
    const auto& scan = w.withheld.scans[run.steps[k].scan_index];
    odometry_fit += fitter.fit(scan, *pose_at(run.dead_reckoning, scan.t, 1e-6)).fraction;
  }
  odometry_fit /= double(q.updates.size());
  std::cout << "tracking: converged at update " << *q.converged_update << ", scan fit " << q.mean_fit
            << " (dead reckoning " << odometry_fit << ")\n";
  EXPECT_LT(odometry_fit, q.mean_fit - 0.1);
}

TEST(RunQuality, GlobalRunConvergesAndIsRightFromThere) {
  const auto& w = world();
  const LikelihoodFieldModel model(w.map);
  LocalizerConfig config;
  config.global = true;
  config.filter.particles.initial = 5000;
  const auto run = run_localization(w.withheld, w.map, EliazarParrMotionModel(), model, config, {}, 5);
  const ScanFitter fitter(w.map, LaserModelConfig{});
  const auto q = assess_run(run, w.withheld, &fitter);
  ASSERT_TRUE(q.converged_update.has_value());
  std::cout << "global: converged at update " << *q.converged_update << " of " << q.updates.size() << ", "
            << q.jumps.size() << " jumps";
  for (const auto j : q.jumps) std::cout << " " << j;
  std::cout << "\n";
  EXPECT_GT(run.steps.front().spread.xy, 1.0);  // the initial set: uniform over the map
  EXPECT_LT(run.steps.front().spread.weight_near, 0.95);
  EXPECT_LE(*q.converged_update, 25u);
  // The mean moves onto the robot during the global start (GlobalStartConfig: its hypotheses are
  // kept apart for a few updates, so it may move from one to the next), then follows the odometry.
  EXPECT_LE(q.jumps.size(), config.filter.global_start.updates);
  for (const auto j : q.jumps) EXPECT_LE(j, *q.converged_update) << "a jump after convergence";
  ASSERT_TRUE(q.mean_fit_converged.has_value());
  EXPECT_GT(*q.mean_fit_converged, 0.9);
  // The reference-free verdict holds against the withheld truth.
  const formats::Trajectory tail(run.mean.begin() + long(*q.converged_update), run.mean.end());
  const auto e = compare_trajectories(tail, w.log.groundtruth);
  ASSERT_TRUE(e.ok());
  EXPECT_LE(e->mean_xy, 0.15);
}

TEST(RunQuality, KidnappingIsAJumpTheOdometryDoesNotShow) {
  const auto& w = world();
  // The run, then the robot carried back to the start (odometry continues) and driven again.
  formats::RobotLog log;
  const std::size_t before = 150;
  log.scans.assign(w.log.scans.begin(), w.log.scans.begin() + long(before));
  const double t0 = log.scans.back().t + 0.1;
  const auto odom0 = log.scans.back().robot_pose;
  for (const auto& scan : w.log.scans) {
    auto s = scan;
    s.t += t0;
    s.robot_pose = formats::compose(odom0, formats::between(scan.robot_pose, w.log.scans.front().robot_pose));
    s.laser_pose = formats::compose(s.robot_pose, {0.1, 0.0, 0.0});
    log.scans.push_back(s);
  }
  const LikelihoodFieldModel model(w.map);
  LocalizerConfig config;
  config.filter.particles = {.initial = 500, .max = ParticleCount::kDefaultMax};
  const auto run = run_localization(log, w.map, EliazarParrMotionModel(), model, config, w.start(), 6);
  const ScanFitter fitter(w.map, LaserModelConfig{});
  const auto q = assess_run(run, log, &fitter);
  ASSERT_FALSE(q.jumps.empty());
  for (const std::size_t k : q.jumps) EXPECT_GE(run.steps[k].t, t0) << "update " << k << " flagged before the kidnapping";
  // The scans stop fitting right after the kidnapping, before recovery finds the robot again.
  const std::size_t first_after = std::size_t(std::find_if(q.updates.begin(), q.updates.end(),
                                                           [&](const UpdateQuality& u) { return u.t >= t0; }) -
                                              q.updates.begin());
  ASSERT_LT(first_after, q.updates.size());
  EXPECT_LT(q.updates[first_after].fit->fraction, 0.6);
  EXPECT_GT(q.updates.back().fit->fraction, 0.9);
}

}  // namespace
}  // namespace texgrid::localize
