// Scan matching on the likelihood field (refine_poses) and the global start that uses it
// (GlobalStartConfig): refined poses end near the true pose and fit no worse; the start's first
// updates refine and anneal, the later ones do not.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "localize/core/localization_run.hpp"
#include "localize/core/pose_refine.hpp"
#include "localize/laser/laser_models.hpp"
#include "testing/localize_fixtures.hpp"

namespace texgrid::localize {
namespace {

TEST(PoseRefine, MovesOffsetPosesOntoTheTruePose) {
  const auto map = fixtures::make_world();
  const auto log = fixtures::make_run(map, 21);
  const LikelihoodFieldModel model(map);
  const std::size_t k = log.scans.size() / 2;
  const Observation z{log.scans[k].t, &log.scans[k], nullptr, &log};
  const auto truth = formats::to_pose2(log.groundtruth[k].pose);
  const std::vector<formats::Pose2> offsets = {
      {0.3, -0.2, 0.07}, {-0.25, 0.25, -0.06}, {0.0, 0.35, 0.0}, {0.2, 0.0, -0.08}};
  std::vector<formats::Pose2> poses;
  for (const auto& o : offsets) poses.push_back({truth.x + o.x, truth.y + o.y, formats::wrap_angle(truth.yaw + o.yaw)});
  std::vector<double> ll(poses.size()), start(poses.size());
  weigh_particles(model, z, poses, ll);
  start = ll;
  refine_poses(model, z, poses, ll, {});
  std::vector<double> check(poses.size()), at_truth(1);
  weigh_particles(model, z, poses, check);
  weigh_particles(model, z, std::vector<formats::Pose2>{truth}, at_truth);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double before = std::hypot(offsets[i].x, offsets[i].y);
    const double after = std::hypot(poses[i].x - truth.x, poses[i].y - truth.y);
    // The field is flat within about a cell or two of the true pose (5 cm cells, sigma_hit 0.2 m):
    // the search ends on that plateau, fitting as well as the true pose, not on it exactly.
    EXPECT_LT(after, 0.15) << "offset " << i << " started " << before << " m off";
    EXPECT_LT(after, before) << "offset " << i;
    EXPECT_LT(std::abs(formats::wrap_angle(poses[i].yaw - truth.yaw)), 0.03) << "offset " << i;
    EXPECT_GT(ll[i], start[i] + 10.0) << "offset " << i << ": refining must fit much better than the offset pose";
    EXPECT_GE(ll[i], at_truth[0] - 1.0) << "offset " << i << ": as well as the true pose";
    EXPECT_DOUBLE_EQ(ll[i], check[i]) << "the returned log-likelihood is the refined pose's";
  }
}

TEST(PoseRefine, GlobalStartRefinesAndAnnealsOnlyItsFirstUpdates) {
  const auto map = fixtures::make_world();
  const auto log = fixtures::make_run(map, 21);
  const LikelihoodFieldModel model(map);
  LocalizerConfig config;
  config.global = true;
  config.filter.particles.initial = 2000;
  const auto& start = config.filter.global_start;
  ASSERT_GE(start.updates, 2u);
  const auto result = run_localization(log, map, EliazarParrMotionModel(), model, config, {}, 5);
  ASSERT_GT(result.steps.size(), start.updates + 2);
  double exponent = 0.0;
  for (std::size_t k = 1; k <= start.updates; ++k) {
    const auto& s = result.steps[k].stats;
    EXPECT_TRUE(s.refined) << "update " << k;
    EXPECT_GT(s.likelihood_exponent, exponent) << "the exponent rises, update " << k;
    EXPECT_LT(s.likelihood_exponent, 1.0);
    exponent = s.likelihood_exponent;
  }
  EXPECT_NEAR(result.steps[1].stats.likelihood_exponent, start.first_exponent, 1e-12);
  for (std::size_t k = start.updates + 1; k < result.steps.size(); ++k) {
    EXPECT_FALSE(result.steps[k].stats.refined) << "update " << k;
    EXPECT_EQ(result.steps[k].stats.likelihood_exponent, 1.0);
  }
  ASSERT_TRUE(result.convergence_step.has_value());
  EXPECT_TRUE(result.stays_converged);
  // A tracking start (not global) never refines.
  config.global = false;
  const auto tracked = run_localization(log, map, EliazarParrMotionModel(), model, config,
                                        formats::to_pose2(log.groundtruth.front().pose), 5);
  for (const auto& s : tracked.steps) EXPECT_FALSE(s.stats.refined);
}

}  // namespace
}  // namespace texgrid::localize
