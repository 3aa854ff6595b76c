// texgrid floor --from-log, localize and eval end to end, and their answers to bad inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "formats/robot_log.hpp"
#include "formats/trajectory.hpp"
#include "localize/eval/eval.hpp"
#include "testing/data_paths.hpp"
#include "testing/localize_fixtures.hpp"
#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"

namespace texgrid::localize {
namespace {

namespace fs = std::filesystem;

/// Exit code of `texgrid -q ARGS` (stdout kept, stderr dropped).
int texgrid(const std::string& args) {
  return texgrid::testing::run_shell(texgrid::testing::texgrid_binary() + " -q " + args + " 2>/dev/null");
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

class LocalizeCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    temp_ = std::make_unique<texgrid::testing::TempDir>("localize_cli");
    dir_ = temp_->path();
    // A simulated run whose scans carry the true poses (the map is built from them); localize
    // then degrades the odometry itself.
    const auto world = fixtures::make_world();
    auto log = fixtures::make_run(world, 31);
    for (std::size_t i = 0; i < log.scans.size(); ++i) {
      const auto p = formats::to_pose2(log.groundtruth[i].pose);
      log.scans[i].robot_pose = p;
      log.scans[i].laser_pose = formats::compose(p, {0.1, 0.0, 0.0});
    }
    ASSERT_TRUE(formats::write_robot_log(dir_ / "run", log).ok());
  }
  static void TearDownTestSuite() { temp_.reset(); }
  static inline std::unique_ptr<texgrid::testing::TempDir> temp_;
  static fs::path dir_;
};
fs::path LocalizeCli::dir_;

TEST_F(LocalizeCli, FloorLocalizeEval) {
  ASSERT_EQ(texgrid("floor --from-log " + (dir_ / "run").string() + " -o " + (dir_ / "map").string()), 0);
  for (const char* f : {"floor.yaml", "floor.pgm", "floor_color.png"}) EXPECT_TRUE(fs::exists(dir_ / "map" / f)) << f;
  const auto out = dir_ / "out";
  ASSERT_EQ(texgrid("localize " + (dir_ / "map").string() + " " + (dir_ / "run").string() +
                    " --sensor laser --particles 300 --odom-noise 0.05,0.05,0.02 --seed 4 -o " + out.string()),
            0);
  for (const char* f : {"trajectory_best.tum", "trajectory_mean.tum", "summary.json", "plots/trajectories.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  for (const char* f : {"reference.tum", "plots/quality.png"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto summary = read_json(out / "summary.json");
  EXPECT_TRUE(summary["odometry_degraded"].get<bool>());  // asked for: --odom-noise
  EXPECT_EQ(summary["odometry_noise"]["translation_sigma"].get<double>(), 0.05);
  EXPECT_EQ(summary["reference"]["source"], "groundtruth");  // the run folder's groundtruth.tum
  EXPECT_EQ(summary["particles"].size(), summary["updates"].get<std::size_t>());
  // Truth-based convergence and the reference-free measures side by side.
  ASSERT_TRUE(summary["convergence_step"].is_number());
  ASSERT_TRUE(summary["converged_update"].is_number());
  EXPECT_LE(summary["converged_update"].get<int>(), 5);
  const auto& quality = summary["quality"];
  EXPECT_EQ(quality["scan_fit"].size(), summary["updates"].get<std::size_t>());
  EXPECT_EQ(quality["spread_xy_m"].size(), summary["updates"].get<std::size_t>());
  EXPECT_GT(quality["mean_scan_fit"].get<double>(), 0.85);
  EXPECT_TRUE(quality["jump_updates"].empty());
  EXPECT_GT(summary["errors"]["dead_reckoning"]["max_xy_m"].get<double>(), 0.3);
  EXPECT_LE(summary["errors"]["best"]["mean_xy_m"].get<double>(), 0.10);

  const auto json_out = dir_ / "eval.json";
  ASSERT_EQ(texgrid("eval " + (out / "trajectory_best.tum").string() + " " + (dir_ / "run/groundtruth.tum").string() +
                    " --json > " + json_out.string()),
            0);
  const auto eval = read_json(json_out);
  EXPECT_NEAR(eval["mean_xy_m"].get<double>(), summary["errors"]["best"]["mean_xy_m"].get<double>(), 1e-3);
  EXPECT_GT(eval["matched"].get<int>(), 20);
}

TEST_F(LocalizeCli, BadInputs) {
  const auto run = (dir_ / "run").string();
  // Missing map, missing log, malformed log line, unknown model / sensor / camera gap scoring, missing -o.
  EXPECT_EQ(texgrid("localize " + (dir_ / "nomap").string() + " " + run + " -o " + (dir_ / "o1").string()), 2);
  ASSERT_EQ(texgrid("floor --from-log " + run + " -o " + (dir_ / "map2").string()), 0);
  const auto map = (dir_ / "map2").string();
  EXPECT_EQ(texgrid("localize " + map + " " + (dir_ / "nolog.clf").string() + " -o " + (dir_ / "o2").string()), 2);
  {
    std::ofstream bad(dir_ / "bad.clf");
    bad << "ODOM 0 0 0 0 0 0 1.0 host 1.0\nFLASER 3 1.0 2.0\n";
  }
  EXPECT_EQ(texgrid("localize " + map + " " + (dir_ / "bad.clf").string() + " -o " + (dir_ / "o3").string()), 2);
  EXPECT_EQ(texgrid("floor --from-log " + (dir_ / "bad.clf").string() + " -o " + (dir_ / "o4").string()), 2);
  EXPECT_EQ(texgrid("localize " + map + " " + run + " --model nope -o " + (dir_ / "o5").string()), 1);
  EXPECT_EQ(texgrid("localize " + map + " " + run + " --sensor sonar -o " + (dir_ / "o6").string()), 1);
  EXPECT_EQ(texgrid("localize " + map + " " + run + " --sensor camera --camera-gaps blur -o " + (dir_ / "o6").string()), 1);
  EXPECT_EQ(texgrid("localize " + map + " " + run), 1);
  EXPECT_EQ(texgrid("localize " + map + " " + run + " --odom-noise 1,2 -o " + (dir_ / "o7").string()), 1);
  EXPECT_EQ(texgrid("localize " + map + " " + run + " --odom-noise auto -o " + (dir_ / "o7").string()), 1);
  // A reference is one thing: a file or the log's poses, not both; a bad file is named with its line.
  EXPECT_EQ(texgrid("localize " + map + " " + run + " --reference " + (dir_ / "run/groundtruth.tum").string() +
                    " --reference-from-log -o " + (dir_ / "o8").string()),
            1);
  {
    std::ofstream bad(dir_ / "bad.tum");
    bad << "0.0 1 2 0 0 0 0 1\n0.1 1 two 0 0 0 0 1\n";
  }
  EXPECT_EQ(texgrid("localize " + map + " " + run + " --reference " + (dir_ / "bad.tum").string() + " -o " +
                    (dir_ / "o9").string()),
            2);
  EXPECT_EQ(texgrid("localize " + map + " " + run + " --reference " + (dir_ / "missing.tum").string() + " -o " +
                    (dir_ / "o9").string()),
            2);
  EXPECT_FALSE(fs::exists(dir_ / "o9" / "summary.json"));
  // The reference is an input: localize does not write over it.
  fs::create_directories(dir_ / "o10");
  fs::copy_file(dir_ / "run/groundtruth.tum", dir_ / "o10/reference.tum");
  EXPECT_EQ(texgrid("localize " + map + " " + run + " --reference " + (dir_ / "o10/reference.tum").string() + " -o " +
                    (dir_ / "o10").string()),
            2);
  EXPECT_FALSE(fs::exists(dir_ / "o10" / "summary.json"));
  EXPECT_EQ(texgrid("floor --from-log " + run), 1);
  EXPECT_EQ(texgrid("eval " + (dir_ / "none.tum").string() + " " + (dir_ / "run/groundtruth.tum").string()), 2);
  EXPECT_FALSE(fs::exists(dir_ / "o3" / "summary.json"));
}

TEST_F(LocalizeCli, MotionYamlBesideTheLogOrTheMap) {
  const auto map = dir_ / "map_motion", run = dir_ / "run_motion";
  ASSERT_EQ(texgrid("floor --from-log " + (dir_ / "run").string() + " -o " + map.string()), 0);
  fs::copy(dir_ / "run", run, fs::copy_options::recursive);
  std::ofstream(map / "motion.yaml") << "sigma_dd: 0.2\nalpha1: 0.07\nalpha2: 0.04\n";
  std::ofstream(run / "motion.yaml") << "# this robot\nmodel: odometry\nalpha1: 0.03\n";
  const std::string base = "localize " + map.string() + " " + run.string() + " --particles 200 --no-plots --seed 2 ";
  auto localize = [&](const std::string& args, const std::string& out) { return texgrid(base + args + " -o " + (dir_ / out).string()); };
  ASSERT_EQ(localize("", "m1"), 0);
  auto summary = read_json(dir_ / "m1/summary.json");
  EXPECT_EQ(summary["motion"], "odometry");  // the log's motion.yaml chose the model
  const auto& parameters = summary["motion_noise"]["parameters"];
  EXPECT_EQ(parameters["alpha1"].get<double>(), 0.03);  // the log's over the map's
  EXPECT_EQ(parameters["alpha2"].get<double>(), 0.04);  // the map's
  EXPECT_EQ(parameters["alpha3"].get<double>(), 0.02);  // the default
  EXPECT_EQ(summary["motion_noise"]["files"].size(), 2u);
  EXPECT_LE(summary["errors"]["mean"]["mean_xy_m"].get<double>(), 0.15);
  ASSERT_EQ(localize("--motion-noise alpha1=0.05,alpha4=0.02", "m2"), 0);
  summary = read_json(dir_ / "m2/summary.json");
  EXPECT_EQ(summary["motion_noise"]["parameters"]["alpha1"].get<double>(), 0.05);  // the command line over both
  EXPECT_EQ(summary["motion_noise"]["parameters"]["alpha4"].get<double>(), 0.02);
  ASSERT_EQ(localize("--motion eliazar-parr", "m3"), 0);
  summary = read_json(dir_ / "m3/summary.json");
  EXPECT_EQ(summary["motion"], "eliazar-parr");
  EXPECT_EQ(summary["motion_noise"]["parameters"]["sigma_dd"].get<double>(), 0.2);
  EXPECT_FALSE(summary["motion_noise"]["parameters"].contains("alpha1"));
  // Bad values: a file's are bad input (exit 2), the command line's a usage error (exit 1).
  EXPECT_EQ(localize("--motion-noise alpha9=1", "m4"), 1);
  EXPECT_EQ(localize("--motion-noise sigma_dd=-1", "m4"), 1);
  EXPECT_EQ(localize("--motion ackermann", "m4"), 1);
  std::ofstream(run / "motion.yaml") << "alpha1: -0.1\n";
  EXPECT_EQ(localize("", "m4"), 2);
  std::ofstream(run / "motion.yaml") << "alpha9: 0.1\n";
  EXPECT_EQ(localize("", "m4"), 2);
  EXPECT_FALSE(fs::exists(dir_ / "m4/summary.json"));
}

std::vector<formats::StampedPose> read_tum_file(const fs::path& path) {
  auto t = formats::read_tum(path);
  EXPECT_TRUE(t.ok()) << path;
  return t.ok() ? *t : formats::Trajectory{};
}

/// A real CARMEN log (SLAM-corrected poses as its odometry) and a map made from its first scans.
class LocalizeRealLog : public LocalizeCli {
 protected:
  static fs::path log() { return texgrid::testing::real_data("carmen_corrected/aces-corrected.log.gz"); }
  static std::string map() {
    const auto dir = dir_ / "aces";
    if (!fs::exists(dir / "floor.yaml")) {
      EXPECT_EQ(texgrid("floor --from-log " + log().string() + " --max-scans 150 --max-range 20 -o " + dir.string()), 0);
    }
    return dir.string();
  }
  static std::string localize(const std::string& args, const fs::path& out) {
    return "localize " + map() + " " + log().string() + " --sensor laser --max-scans 150 --max-range 20 " + args +
           " -o " + out.string();
  }
};

TEST_F(LocalizeRealLog, WithheldPosesGiveQualityButNoErrors) {
  if (!fs::exists(log())) GTEST_SKIP() << log() << " absent";
  const auto out = dir_ / "aces_withheld";
  ASSERT_EQ(texgrid(localize("--particles 500", out)), 0);
  const auto summary = read_json(out / "summary.json");
  EXPECT_FALSE(summary["odometry_degraded"].get<bool>());
  EXPECT_FALSE(summary.contains("odometry_noise"));
  EXPECT_TRUE(summary["reference"].is_null());
  EXPECT_FALSE(summary.contains("errors"));
  EXPECT_FALSE(summary.contains("convergence_step"));
  EXPECT_FALSE(fs::exists(out / "reference.tum"));
  for (const char* f : {"plots/trajectories.png", "plots/quality.png", "plots/particles_step_0000.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  ASSERT_TRUE(summary["converged_update"].is_number());
  EXPECT_LE(summary["converged_update"].get<int>(), 5);
  EXPECT_GT(summary["quality"]["mean_scan_fit"].get<double>(), 0.8);
  EXPECT_TRUE(summary["quality"]["jump_updates"].empty());
  // The odometry is the log's, untouched: dead reckoning starts at the log's first pose and
  // repeats the log's poses (the map frame is the log's here).
  auto read = formats::read_robot_log(log());
  ASSERT_TRUE(read.ok());
  const auto dead_reckoning = read_tum_file(out / "dead_reckoning.tum");
  ASSERT_EQ(dead_reckoning.size(), 150u);
  double worst = 0.0;
  for (std::size_t i = 0; i < dead_reckoning.size(); ++i) {
    const auto p = formats::to_pose2(dead_reckoning[i].pose);
    worst = std::max(worst, std::hypot(p.x - read->scans[i].robot_pose.x, p.y - read->scans[i].robot_pose.y));
  }
  EXPECT_LT(worst, 1e-6);
}

/// The log's own poses (SLAM-corrected), held back from localize: the check on its verdict.
formats::Trajectory withheld_poses(const fs::path& log) {
  auto read = formats::read_robot_log(log);
  EXPECT_TRUE(read.ok());
  formats::Trajectory poses;
  if (read.ok())
    for (const auto& scan : read->scans) poses.push_back({scan.t, formats::to_pose3(scan.robot_pose)});
  return poses;
}

/// Mean XY error of trajectory_mean.tum's poses from `first_update` on against the withheld poses.
double error_from(const fs::path& out, std::size_t first_update, const formats::Trajectory& withheld) {
  const auto mean = read_tum_file(out / "trajectory_mean.tum");
  if (first_update >= mean.size()) return 1e9;
  const auto e = compare_trajectories(formats::Trajectory(mean.begin() + long(first_update), mean.end()), withheld);
  return e.ok() ? e->mean_xy : 1e9;
}

TEST_F(LocalizeRealLog, GlobalStartConvergesWithoutAReference) {
  if (!fs::exists(log())) GTEST_SKIP() << log() << " absent";
  const auto withheld = withheld_poses(log());
  // Default global start: 40 candidates per particle at the first update.
  const auto out = dir_ / "aces_global";
  ASSERT_EQ(texgrid(localize("--global --particles 3000 --seed 2 --no-plots", out)), 0);
  auto summary = read_json(out / "summary.json");
  EXPECT_FALSE(summary.contains("errors"));
  ASSERT_TRUE(summary["converged_update"].is_number());
  std::size_t converged = summary["converged_update"].get<std::size_t>();
  EXPECT_LE(converged, 5u);
  EXPECT_GT(summary["quality"]["mean_scan_fit"].get<double>(), 0.9);
  EXPECT_LE(error_from(out, converged, withheld), 0.15);  // the verdict holds against the withheld poses
  // One candidate per particle, with ROS amcl's KLD floor of 100 particles: uniform draws weighed
  // once used to collapse onto ACES's look-alike corridors again and again (converged after update
  // 10, or never, on seeds 2-4). The coarse-to-fine start (GlobalStartConfig: every draw refined by
  // scan matching, annealed weights) finds the robot from one draw per particle as well, and the
  // estimate makes no jump the odometry does not show once converged.
  const auto hard = dir_ / "aces_global_1";
  ASSERT_EQ(texgrid(localize("--global --global-candidates 1 --particles 3000 --min-particles 100 --seed 2 --no-plots", hard)), 0);
  summary = read_json(hard / "summary.json");
  ASSERT_TRUE(summary["converged_update"].is_number());
  converged = summary["converged_update"].get<std::size_t>();
  const auto& q = summary["quality"];
  std::cout << "ACES global, 1 candidate: converged at update " << converged << ", " << q["odometry_jumps"]
            << " jumps, scan fit from there " << q["mean_scan_fit_converged"] << "\n";
  EXPECT_LE(converged, 10u);
  ASSERT_TRUE(q.contains("mean_scan_fit_converged"));
  for (const auto& j : q["jump_updates"]) EXPECT_LE(j.get<std::size_t>(), converged) << "a jump after convergence";
  EXPECT_GT(q["mean_scan_fit_converged"].get<double>(), 0.9);
  EXPECT_LE(error_from(hard, converged, withheld), 0.15);
}

TEST_F(LocalizeRealLog, ReferenceFromLogGivesErrors) {
  if (!fs::exists(log())) GTEST_SKIP() << log() << " absent";
  const auto out = dir_ / "aces_out";
  ASSERT_EQ(texgrid(localize("--particles 500 --reference-from-log --odom-noise default", out)), 0);
  const auto summary = read_json(out / "summary.json");
  EXPECT_TRUE(summary["odometry_degraded"].get<bool>());  // asked for
  EXPECT_EQ(summary["reference"]["source"], "log");
  EXPECT_LE(summary["errors"]["mean"]["mean_xy_m"].get<double>(), 0.15);
  EXPECT_GT(summary["errors"]["dead_reckoning"]["max_xy_m"].get<double>(), 0.3);
  ASSERT_TRUE(summary["converged_update"].is_number());
  EXPECT_TRUE(fs::exists(out / "reference.tum"));
  // The reference is the log's poses as recorded, before the odometry was degraded.
  const auto reference = read_tum_file(out / "reference.tum");
  auto read = formats::read_robot_log(log());
  ASSERT_TRUE(read.ok());
  ASSERT_EQ(reference.size(), 150u);
  EXPECT_NEAR(formats::to_pose2(reference.back().pose).x, read->scans[149].robot_pose.x, 1e-6);
}

}  // namespace
}  // namespace texgrid::localize
