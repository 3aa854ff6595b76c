// Maximum-likelihood motion-model fit: recovers the simulator's odometry noise and known odometry
// model parameters, is a likelihood maximum, and refuses data it cannot learn from.
#include <gtest/gtest.h>

#include <random>

#include "localize/core/motion_fit.hpp"
#include "sim/motion_noise.hpp"
#include "sim/robot_sim.hpp"

namespace texgrid::localize {
namespace {

using formats::Pose2;

/// A true path through `n` random waypoints in a 20 m square (turns in place, straight legs).
std::vector<Pose2> random_path(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coordinate(0.0, 20.0);
  std::vector<Eigen::Vector2d> waypoints;
  for (int i = 0; i < n; ++i) waypoints.emplace_back(coordinate(rng), coordinate(rng));
  return sim::waypoint_path(waypoints, sim::RobotConfig{});
}

double parameter(const MotionFit& fit, const std::string& name) {
  for (const auto& [n, v] : fit.parameters)
    if (n == name) return v;
  ADD_FAILURE() << name << " was not fitted";
  return 0.0;
}

TEST(MotionFit, RecoversTheSimulatedRobotsOdometryNoise) {
  // The simulator corrupts each integration step with sim::MotionNoise; the fit sees the odometry
  // and the true path at every step. Seeds 1 and 2, asserted alike (nothing tuned on them).
  const sim::MotionNoise truth_noise;
  for (std::uint64_t seed : {1u, 2u}) {
    const auto path = random_path(40, seed);
    std::mt19937_64 rng(seed * 7919);
    const auto odometry = sim::simulate_odometry(path, truth_noise, rng);
    const auto samples = motion_samples(odometry, path);
    const auto fit = fit_motion_model("eliazar-parr", samples);
    ASSERT_TRUE(fit.ok()) << fit.error().message;
    const std::pair<const char*, double> expected[] = {
        {"sigma_dd", truth_noise.sigma_dd}, {"sigma_dt", truth_noise.sigma_dt}, {"sigma_cd", truth_noise.sigma_cd},
        {"sigma_ct", truth_noise.sigma_ct}, {"sigma_td", truth_noise.sigma_td}, {"sigma_tt", truth_noise.sigma_tt}};
    for (const auto& [name, value] : expected) EXPECT_NEAR(parameter(*fit, name), value, 0.2 * value) << name << " seed " << seed;
    for (const auto& [name, value] : fit->parameters) EXPECT_FALSE(name.starts_with("mu_")) << name;
    // Means as well: a larger model, so at least as likely.
    MotionFitConfig with_bias;
    with_bias.fit_bias = true;
    const auto biased = fit_motion_model("eliazar-parr", samples, {}, with_bias);
    ASSERT_TRUE(biased.ok());
    EXPECT_GE(biased->log_likelihood, fit->log_likelihood - 1e-6 * std::abs(fit->log_likelihood));
    // Better than the defaults the localizer starts from.
    EXPECT_GT(fit->log_likelihood, fit->start_log_likelihood);
    EXPECT_EQ(fit->samples_skipped, 0u);
    EXPECT_EQ(fit->residuals.size(), 3u);
  }
}

TEST(MotionFit, RecoversKnownOdometryModelParameters) {
  // Increments mixing straight runs, arcs and turns in place, and the other increment drawn from
  // the odometry model itself with known alphas, in both directions: the true motion given the
  // odometry (the filter's sampling, the fit's default) and the odometry given the true motion
  // (MotionFitConfig::spreads_from_reference).
  OdometryModelConfig known{0.01, 0.004, 0.02, 0.003};
  const OdometryMotionModel model(known);
  for (bool from_reference : {false, true}) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> trans(0.0, 0.4), turn(-0.6, 0.6);
    std::bernoulli_distribution in_place(0.2);
    std::vector<MotionSample> samples;
    for (int i = 0; i < 4000; ++i) {
      const double d = in_place(rng) ? 0.0 : trans(rng), heading = turn(rng) * 0.3, yaw = turn(rng);
      const Pose2 given{d * std::cos(heading), d * std::sin(heading), yaw};
      const Pose2 drawn = model.sample({}, given, rng);
      samples.push_back(from_reference ? MotionSample{drawn, given} : MotionSample{given, drawn});
    }
    MotionFitConfig config;
    config.spreads_from_reference = from_reference;
    const auto fit = fit_motion_model("odometry", samples, {}, config);
    ASSERT_TRUE(fit.ok()) << fit.error().message;
    EXPECT_NEAR(parameter(*fit, "alpha1"), known.alpha1, 0.2 * known.alpha1) << from_reference;
    EXPECT_NEAR(parameter(*fit, "alpha2"), known.alpha2, 0.2 * known.alpha2) << from_reference;
    EXPECT_NEAR(parameter(*fit, "alpha3"), known.alpha3, 0.2 * known.alpha3) << from_reference;
    EXPECT_NEAR(parameter(*fit, "alpha4"), known.alpha4, 0.2 * known.alpha4) << from_reference;
    EXPECT_GT(fit->log_likelihood, fit->start_log_likelihood);
  }
}

TEST(MotionFit, IsALikelihoodMaximum) {
  const auto path = random_path(12, 5);
  std::mt19937_64 rng(3);
  const auto odometry = sim::simulate_odometry(path, sim::MotionNoise{}, rng);
  const auto samples = motion_samples(odometry, path);
  const auto fit = fit_motion_model("eliazar-parr", samples);
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  const auto ll = motion_log_likelihood("eliazar-parr", samples, fit->config);
  ASSERT_TRUE(ll.ok());
  EXPECT_NEAR(*ll, fit->log_likelihood, 1e-6 * std::abs(*ll));
  for (const auto& [name, value] : fit->parameters) {
    if (!name.starts_with("sigma_")) continue;
    for (double factor : {0.9, 1.1}) {
      MotionNoiseConfig moved = fit->config;
      ASSERT_TRUE(set_motion_parameter(moved, name, value * factor).ok());
      EXPECT_LT(*motion_log_likelihood("eliazar-parr", samples, moved), *ll) << name << " x" << factor;
    }
  }
}

TEST(MotionFit, AParameterNoStepInformsKeepsItsStartValue) {
  // Straight driving only: nothing says how turning adds noise.
  std::vector<Pose2> path, odometry;
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0.0, 0.003);
  for (int i = 0; i < 50; ++i) {
    path.push_back({0.1 * i, 0.0, 0.0});
    odometry.push_back({0.1 * i + noise(rng), noise(rng), 0.0});
  }
  const auto fit = fit_motion_model("eliazar-parr", motion_samples(odometry, path));
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  for (const auto& [name, value] : fit->parameters) EXPECT_FALSE(name.ends_with("t")) << name << " fitted without turns";
  EXPECT_EQ(fit->config.eliazar_parr.sigma_tt, MotionNoiseConfig{}.eliazar_parr.sigma_tt);
}

TEST(MotionFit, RefusesWhatItCannotLearnFrom) {
  const auto path = random_path(6, 4);
  // Unknown model.
  EXPECT_EQ(fit_motion_model("ackermann", motion_samples(path, path)).error().code, ErrorCode::kUsage);
  // The reference equals the odometry.
  const auto same = fit_motion_model("eliazar-parr", motion_samples(path, path));
  ASSERT_FALSE(same.ok());
  EXPECT_EQ(same.error().code, ErrorCode::kBadInput);
  // A robot that never moves.
  const std::vector<Pose2> still(30, Pose2{1.0, 2.0, 0.5});
  const auto stationary = fit_motion_model("odometry", motion_samples(still, still));
  ASSERT_FALSE(stationary.ok());
  EXPECT_EQ(stationary.error().code, ErrorCode::kBadInput);
  EXPECT_NE(stationary.error().message.find("0 of 29 steps"), std::string::npos) << stationary.error().message;
  // Too few steps; mismatched lengths give no samples.
  const std::vector<Pose2> two = {path[0], path[1]};
  EXPECT_EQ(fit_motion_model("eliazar-parr", motion_samples(two, two)).error().code, ErrorCode::kBadInput);
  EXPECT_TRUE(motion_samples(path, two).empty());
}

}  // namespace
}  // namespace texgrid::localize
