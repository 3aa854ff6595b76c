// texgrid calibrate-motion end to end: a simulated log whose odometry carries known noise per
// increment, the fitted motion.yaml read back the way localize reads it, and bad inputs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sys/wait.h>
#include <unistd.h>

#include "formats/motion_yaml.hpp"
#include "formats/robot_log.hpp"
#include "localize/core/motion_noise.hpp"
#include "sim/motion_noise.hpp"
#include "sim/robot_sim.hpp"
#include "testing/data_paths.hpp"
#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"

namespace texgrid::localize {
namespace {

namespace fs = std::filesystem;

/// Exit code of `texgrid -q ARGS`, its stdout in `stdout_file`.
int texgrid(const std::string& args, const fs::path& stdout_file = "/dev/null") {
  return texgrid::testing::run_texgrid("-q " + args, stdout_file);
}

/// Scans every sixth step of a random waypoint path; the scans' odometry is the true scan-to-scan
/// increments corrupted by `noise` (sim::simulate_odometry), ground truth at the scan times.
formats::RobotLog simulated_log(const sim::MotionNoise& noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coordinate(0.0, 20.0);
  std::vector<Eigen::Vector2d> waypoints;
  for (int i = 0; i < 40; ++i) waypoints.emplace_back(coordinate(rng), coordinate(rng));
  const auto path = sim::waypoint_path(waypoints, sim::RobotConfig{});
  std::vector<formats::Pose2> truth;
  for (std::size_t i = 0; i < path.size(); i += 6) truth.push_back(path[i]);
  const auto odometry = sim::simulate_odometry(truth, noise, rng);
  formats::RobotLog log;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    formats::LaserScan scan;
    scan.t = 0.5 * double(i);
    scan.start_angle = -1.0, scan.angular_resolution = 0.2, scan.max_range = 4.0;
    scan.ranges.assign(11, 1.5f);
    scan.robot_pose = odometry[i];
    scan.laser_pose = formats::compose(odometry[i], {0.1, 0.0, 0.0});
    log.scans.push_back(scan);
    log.odometry.push_back({scan.t, odometry[i], 0.0, 0.0});
    log.groundtruth.push_back({scan.t, formats::to_pose3(truth[i])});
  }
  return log;
}

class CalibrateMotionCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    temp_ = std::make_unique<texgrid::testing::TempDir>("calibrate_cli");
    dir_ = temp_->path();
    ASSERT_TRUE(formats::write_robot_log(dir_ / "run", simulated_log(noise_, 21)).ok());
  }
  static void TearDownTestSuite() { temp_.reset(); }
  static inline std::unique_ptr<texgrid::testing::TempDir> temp_;
  static fs::path dir_;
  static const sim::MotionNoise noise_;
};
fs::path CalibrateMotionCli::dir_;
const sim::MotionNoise CalibrateMotionCli::noise_{};

TEST_F(CalibrateMotionCli, RecoversTheNoiseAndWritesMotionYamlThatLocalizeReads) {
  const auto out = dir_ / "motion.yaml", json_file = dir_ / "fit.json";
  // Every scan an increment, so each carries exactly the simulated noise.
  ASSERT_EQ(texgrid("calibrate-motion " + (dir_ / "run").string() + " --update-min-d 0 --update-min-a 0 --json --plot " +
                        (dir_ / "residuals.png").string() + " -o " + out.string(),
                    json_file),
            0);
  std::ifstream in(json_file);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["model"], "eliazar-parr");
  EXPECT_GT(fs::file_size(dir_ / "residuals.png"), 1000u);
  EXPECT_GT(j["log_likelihood"].get<double>(), j["default_log_likelihood"].get<double>());
  const auto yaml = formats::read_motion_yaml(out, motion_parameter_names(), motion_model_names());
  ASSERT_TRUE(yaml.ok()) << yaml.error().message;
  EXPECT_EQ(yaml->model, "eliazar-parr");
  std::map<std::string, double> fitted(yaml->parameters.begin(), yaml->parameters.end());
  for (const auto& [name, value] : fitted) EXPECT_DOUBLE_EQ(value, j["parameters"][name].get<double>()) << name;
  // The terms the increments inform well (dominant in their term); the per-radian terms of the
  // along and across motion hide under the per-metre ones when a step both moves and turns.
  const std::pair<const char*, double> expected[] = {{"sigma_dd", noise_.sigma_dd},
                                                     {"sigma_cd", noise_.sigma_cd},
                                                     {"sigma_td", noise_.sigma_td},
                                                     {"sigma_tt", noise_.sigma_tt}};
  for (const auto& [name, value] : expected) {
    ASSERT_TRUE(fitted.contains(name)) << name;
    EXPECT_NEAR(fitted[name], value, 0.2 * value) << name;
  }
}

TEST_F(CalibrateMotionCli, OdometryModelAndTheFilterGate) {
  const auto out = dir_ / "odometry_motion.yaml";
  ASSERT_EQ(texgrid("calibrate-motion " + (dir_ / "run").string() + " --motion odometry -o " + out.string()), 0);
  const auto yaml = formats::read_motion_yaml(out, motion_parameter_names(), motion_model_names());
  ASSERT_TRUE(yaml.ok()) << yaml.error().message;
  EXPECT_EQ(yaml->model, "odometry");
  EXPECT_EQ(yaml->parameters.size(), 4u);
  for (const auto& [name, value] : yaml->parameters) EXPECT_GT(value, 0.0) << name;
}

TEST_F(CalibrateMotionCli, BadInputsExitTwoAndWriteNothing) {
  const auto out = dir_ / "bad" / "motion.yaml";
  fs::create_directories(out.parent_path());
  // No reference: a log without groundtruth.tum.
  auto log = simulated_log(noise_, 3);
  log.groundtruth.clear();
  ASSERT_TRUE(formats::write_robot_log(dir_ / "no_reference", log).ok());
  EXPECT_EQ(texgrid("calibrate-motion " + (dir_ / "no_reference").string() + " -o " + out.string()), 2);
  // A malformed reference file.
  {
    std::ofstream bad(dir_ / "bad.tum");
    bad << "0.0 1 2 3 1 0 0 0\n0.5 1 2 oops 1 0 0 0\n";
  }
  EXPECT_EQ(texgrid("calibrate-motion " + (dir_ / "run").string() + " --reference " + (dir_ / "bad.tum").string() +
                    " -o " + out.string()),
            2);
  // A reference whose times miss the log's.
  {
    std::ofstream late(dir_ / "late.tum");
    late << "1000.0 0 0 0 0 0 0 1\n1000.5 1 0 0 0 0 0 1\n";
  }
  EXPECT_EQ(texgrid("calibrate-motion " + (dir_ / "run").string() + " --reference " + (dir_ / "late.tum").string() +
                    " -o " + out.string()),
            2);
  // The corrected-log case without degradation: the reference is the odometry.
  EXPECT_EQ(texgrid("calibrate-motion " + (dir_ / "no_reference").string() + " --reference-from-log -o " + out.string()), 2);
  // A robot that never moves.
  auto still = simulated_log(noise_, 4);
  for (auto& s : still.scans) s.robot_pose = {1, 1, 0}, s.laser_pose = {1.1, 1, 0};
  for (auto& g : still.groundtruth) g.pose = formats::to_pose3({1, 1, 0});
  ASSERT_TRUE(formats::write_robot_log(dir_ / "still", still).ok());
  EXPECT_EQ(texgrid("calibrate-motion " + (dir_ / "still").string() + " -o " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out));
  // Output onto an input; an unknown model (usage).
  EXPECT_EQ(texgrid("calibrate-motion " + (dir_ / "run").string() + " -o " + (dir_ / "run" / "groundtruth.tum").string()), 2);
  EXPECT_EQ(texgrid("calibrate-motion " + (dir_ / "run").string() + " --motion ackermann -o " + out.string()), 1);
  EXPECT_EQ(texgrid("calibrate-motion " + (dir_ / "missing").string() + " -o " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(std::distance(fs::directory_iterator(out.parent_path()), fs::directory_iterator{}), 0) << "temp files left";
}

TEST_F(CalibrateMotionCli, DegradedCorrectedLogAgainstItsOwnPoses) {
  // A corrected log (odometry = reference), degraded as localize does: the fit learns that noise.
  auto log = simulated_log(sim::MotionNoise{0, 0, 0, 0, 0, 0}, 5);
  log.groundtruth.clear();
  ASSERT_TRUE(formats::write_robot_log(dir_ / "corrected", log).ok());
  const auto out = dir_ / "corrected_motion.yaml";
  ASSERT_EQ(texgrid("calibrate-motion " + (dir_ / "corrected").string() +
                    " --reference-from-log --odom-noise default --seed 3 -o " + out.string()),
            0);
  const auto yaml = formats::read_motion_yaml(out, motion_parameter_names(), motion_model_names());
  ASSERT_TRUE(yaml.ok()) << yaml.error().message;
  std::map<std::string, double> fitted(yaml->parameters.begin(), yaml->parameters.end());
  // OdometryNoiseConfig{} draws 5% of each distance: the along-track spread is of that order.
  EXPECT_GT(fitted["sigma_dd"], 0.02);
  EXPECT_LT(fitted["sigma_dd"], 0.1);
}

TEST_F(CalibrateMotionCli, RecoversTheDegradationOfARealCorrectedLog) {
  // ACES's corrected poses, degraded as localize's --odom-noise default does (OdometryNoiseConfig{}:
  // per increment, distance x (1.03 + 0.05 n), turn + 0.02 d + 0.02 d n + 0.05 T n). Seen from the
  // odometry, the truth is that divided by 1.03: the fit's means and spreads should say so. Seed 5
  // (docs/experiments.md used seed 1).
  const fs::path aces = texgrid::testing::real_data("carmen_corrected/aces-corrected.log.gz");
  if (!fs::exists(aces)) GTEST_SKIP() << aces << " not present";
  const auto out = dir_ / "aces_motion.yaml";
  ASSERT_EQ(texgrid("calibrate-motion " + aces.string() + " --reference-from-log --odom-noise default --seed 5 --fit-bias -o " +
                    out.string()),
            0);
  const auto yaml = formats::read_motion_yaml(out, motion_parameter_names(), motion_model_names());
  ASSERT_TRUE(yaml.ok()) << yaml.error().message;
  std::map<std::string, double> fitted(yaml->parameters.begin(), yaml->parameters.end());
  const std::pair<const char*, double> expected[] = {{"mu_dd", -0.03 / 1.03},   {"sigma_dd", 0.05 / 1.03},
                                                     {"mu_td", -0.02 / 1.03},   {"sigma_td", 0.02 / 1.03},
                                                     {"sigma_tt", 0.05}};
  for (const auto& [name, value] : expected) EXPECT_NEAR(fitted[name], value, 0.2 * std::abs(value)) << name;
}

}  // namespace
}  // namespace texgrid::localize
