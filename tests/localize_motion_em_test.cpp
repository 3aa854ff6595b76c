// calibrate-motion without a reference (Eliazar & Parr's EM, localize/core/motion_em.hpp): on a
// simulated robot whose odometry noise per scan increment is known, EM started from spreads far too
// wide (0.25) ends near the known ones (held-out lab loops, seeds 23-32).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "localize/core/motion_em.hpp"
#include "localize/laser/laser_models.hpp"
#include "sim/motion_noise.hpp"
#include "testing/localize_sim_fixtures.hpp"

namespace texgrid::localize {
namespace {

double parameter(const std::vector<std::pair<std::string, double>>& fitted, const std::string& name) {
  for (const auto& [n, v] : fitted)
    if (n == name) return v;
  ADD_FAILURE() << name << " was not fitted";
  return 0.0;
}

/// The run's scans with odometry re-drawn per scan increment from `noise` (so the truth of the
/// filter's increments is `noise` itself); returns the true poses per scan.
std::vector<formats::Pose2> redraw_odometry(formats::RobotLog& log, const sim::MotionNoise& noise, std::uint64_t seed) {
  std::vector<formats::Pose2> truth;
  for (const auto& s : log.scans) truth.push_back(*pose_at(log.groundtruth, s.t, 0.05));
  std::mt19937_64 rng(seed);
  const auto odometry = sim::simulate_odometry(truth, noise, rng);
  for (std::size_t i = 0; i < log.scans.size(); ++i) {
    auto& s = log.scans[i];
    const auto mount = formats::between(s.laser_pose, s.robot_pose);
    s.robot_pose = odometry[i];
    s.laser_pose = formats::compose(odometry[i], mount);
  }
  return truth;
}

/// The lab loop's noise per scan increment (0.5 m / 25 deg).
sim::MotionNoise lab_noise() {
  sim::MotionNoise known;
  known.sigma_dd = 0.08, known.sigma_dt = 0.01, known.sigma_cd = 0.04, known.sigma_ct = 0.01;
  known.sigma_td = 0.05, known.sigma_tt = 0.08;
  return known;
}

constexpr const char* kSpreads[] = {"sigma_dd", "sigma_dt", "sigma_cd", "sigma_ct", "sigma_td", "sigma_tt"};

double spread(const sim::MotionNoise& n, const std::string& name) {
  if (name == "sigma_dd") return n.sigma_dd;
  if (name == "sigma_dt") return n.sigma_dt;
  if (name == "sigma_cd") return n.sigma_cd;
  if (name == "sigma_ct") return n.sigma_ct;
  if (name == "sigma_td") return n.sigma_td;
  return n.sigma_tt;
}

TEST(MotionFit, RecoversTheLabLoopsNoisePerScanIncrement) {
  // calibrate-motion's fit against the true path on the scans' increments (large steps: the noise
  // is a sizeable part of each). One loop has 95 increments: too few to pin the per-radian terms
  // (over seeds 21-40 one loop's sigma_tt ranges 0.054-0.110), so twenty loops are pooled. Seeds
  // 23-42, not used while making the fit match the simulator (21 and 22 were); every spread within
  // 20%, and the fit beats the wide defaults.
  const sim::MotionNoise known = lab_noise();
  std::vector<MotionSample> samples;
  for (std::uint64_t seed = 23; seed <= 42; ++seed) {
    auto run = sim_fixtures::simulate_run("lab", 0, seed);
    const auto truth = redraw_odometry(run.log, known, seed * 31);
    std::vector<formats::Pose2> odometry;
    for (const auto& s : run.log.scans) odometry.push_back(s.robot_pose);
    const auto loop = motion_samples(odometry, truth);
    samples.insert(samples.end(), loop.begin(), loop.end());
  }
  // Both likelihoods: the true motion given the odometry (calibrate-motion's default, the filter's
  // model) and the odometry given the true motion (the simulator's).
  for (bool from_reference : {false, true}) {
    MotionFitConfig config;
    config.spreads_from_reference = from_reference;
    const auto fit = fit_motion_model("eliazar-parr", samples, {}, config);
    ASSERT_TRUE(fit.ok()) << fit.error().message;
    for (const char* name : kSpreads) {
      const double value = spread(known, name);
      std::cout << (from_reference ? "from the reference: " : "from the odometry: ") << name << " fit "
                << parameter(fit->parameters, name) << " truth " << value << "\n";
      EXPECT_NEAR(parameter(fit->parameters, name), value, 0.2 * value) << name << " from_reference " << from_reference;
    }
    EXPECT_GT(fit->log_likelihood, fit->start_log_likelihood);
  }
}

TEST(MotionEm, RecoversASimulatedRobotsNoiseWithoutReference) {
  // EM without reference poses over ten lab loops (seeds 23-32; 21 and 22 were the seeds looked
  // at while making the E-step match the truth), each with odometry re-drawn per scan increment
  // from known spreads, started 3-25x too wide (0.25 each): every spread ends within 20% of the
  // truth, and nearer to it than EM's own first iterate (one fit to the paths of a filter with
  // the wide start, the trivial baseline). One loop is too few to pin the per-radian terms even
  // against the true path (docs/experiments.md), so the loops pool their increments.
  const sim::MotionNoise known = lab_noise();
  std::vector<sim_fixtures::SimRun> runs;
  std::vector<LikelihoodFieldModel> sensors;
  std::vector<MotionSample> true_samples;
  runs.reserve(10), sensors.reserve(10);
  for (std::uint64_t seed = 23; seed <= 32; ++seed) {
    auto& run = runs.emplace_back(sim_fixtures::simulate_run("lab", 0, seed));
    const auto truth = redraw_odometry(run.log, known, seed * 31);
    std::vector<formats::Pose2> odometry;
    for (const auto& s : run.log.scans) odometry.push_back(s.robot_pose);
    const auto loop = motion_samples(odometry, truth);
    true_samples.insert(true_samples.end(), loop.begin(), loop.end());
  }
  std::vector<MotionEmLog> logs;
  for (const auto& run : runs) {
    const auto& sensor = sensors.emplace_back(run.map, em_laser_config({}, run.map.resolution));
    logs.push_back({&run.log, &run.map, &sensor, run.start()});
  }
  LocalizerConfig config;
  config.update_min_translation = config.update_min_rotation = 0.0;  // every scan is an increment
  // ROS amcl's KLD floor: with texgrid's 500 sigma_dt ends at 0.0063 (37% under; docs/experiments.md).
  config.filter.particles.min = 100;
  for (const char* name : kSpreads) ASSERT_TRUE(set_motion_parameter(config.motion, name, 0.25).ok());
  MotionEmConfig em;
  em.draws = 1;  // ten loops: ten filter runs and 80 smoothed paths per E-step
  const auto result = calibrate_motion_em("eliazar-parr", logs, config, 5, em);
  ASSERT_TRUE(result.ok()) << result.error().message;
  const auto reference = fit_motion_model("eliazar-parr", true_samples);
  ASSERT_TRUE(reference.ok());
  std::cout << result->iterations.size() << " iterations, converged " << result->converged << "\n";
  double first_worst = 0.0, last_worst = 0.0;
  for (const char* name : kSpreads) {
    const double value = spread(known, name), fitted = parameter(result->fit.parameters, name);
    const double first = parameter(result->iterations.front().parameters, name);
    std::cout << name << " em " << fitted << " first iterate " << first << " fit to the true path "
              << parameter(reference->parameters, name) << " truth " << value << "\n";
    EXPECT_NEAR(fitted, value, 0.2 * value) << name;
    first_worst = std::max(first_worst, std::abs(first - value) / value);
    last_worst = std::max(last_worst, std::abs(fitted - value) / value);
  }
  EXPECT_LT(last_worst, first_worst) << "EM must improve on its first iterate";
  EXPECT_GT(result->iterations.back().log_likelihood, result->iterations.front().log_likelihood);
}

}  // namespace
}  // namespace texgrid::localize
