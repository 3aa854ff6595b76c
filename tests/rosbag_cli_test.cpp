// The commands that read and write ROS bags: info, ingest rosbag, localize on a bag (with
// --bag-out), and a simulated run written as a bag localizing exactly as from its log folder.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "formats/grid2d.hpp"
#include "formats/robot_log.hpp"
#include "formats/rosbag/bag.hpp"
#include "formats/rosbag/log_bag.hpp"
#include "formats/trajectory.hpp"
#include "testing/data_paths.hpp"
#include "testing/localize_fixtures.hpp"
#include "testing/poses_fixtures.hpp"
#include "testing/texgrid_cli.hpp"

namespace texgrid::localize {
namespace {

namespace fs = std::filesystem;

/// Exit code of `texgrid -q ARGS` (stdout kept, stderr dropped).
int texgrid(const std::string& args) {
  return texgrid::testing::run_shell(texgrid::testing::texgrid_binary() + " -q " + args + " 2>/dev/null");
}

class RosbagCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("rosbag_cli");
    const auto world = fixtures::make_world();
    ASSERT_TRUE(formats::write_map_server(path("map.yaml"), path("map.pgm"), world));
    log_ = new formats::RobotLog(fixtures::make_run(world, 31));
    // The scans' odometry as odometry readings too, so that the log folder and the bag hold one run.
    for (const auto& s : log_->scans) log_->odometry.push_back({s.t, s.robot_pose, 0.0, 0.0});
    ASSERT_TRUE(formats::write_robot_log(path("run"), *log_));
    ASSERT_TRUE(formats::rosbag::write_robot_log_bag(path("run_bag"), *log_));
  }
  static void TearDownTestSuite() {
    delete log_;
    delete dir_;
  }
  static std::string path(const std::string& name) { return (dir_->path() / name).string(); }
  static testing::TempDir* dir_;
  static formats::RobotLog* log_;
};
testing::TempDir* RosbagCli::dir_ = nullptr;
formats::RobotLog* RosbagCli::log_ = nullptr;

TEST_F(RosbagCli, InfoListsTopicsCountsAndFrames) {
  ASSERT_EQ(texgrid("info " + path("run_bag") + " --json > " + path("info.json")), 0);
  std::ifstream in(path("info.json"));
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["format"], "rosbag");
  std::map<std::string, std::size_t> counts;
  for (const auto& t : j["topics"]) counts[t["name"]] = t["count"];
  EXPECT_EQ(counts["/scan"], log_->scans.size());
  EXPECT_EQ(counts["/odom"], log_->odometry.size());
  EXPECT_EQ(counts["/ground_truth"], log_->groundtruth.size());
  EXPECT_EQ(counts["/tf_static"], 1u);
  EXPECT_NEAR(j["duration_s"].get<double>(), log_->scans.back().t - log_->scans.front().t, 1e-6);
  std::set<std::string> frames;
  for (const auto& f : j["frames"]) frames.insert(f["frame"]);
  EXPECT_EQ(frames, (std::set<std::string>{"odom", "base_link", "laser"}));
  EXPECT_EQ(texgrid("info " + path("run_bag") + " > " + path("info.txt")), 0);
  EXPECT_THAT(testing::read_text(path("info.txt")), ::testing::HasSubstr("laser <- base_link (static, 1 transforms)"));
}

TEST_F(RosbagCli, IngestWritesTheLogFolderOfTheSameRun) {
  ASSERT_EQ(texgrid("ingest rosbag " + path("run_bag") + " --reference-topic /ground_truth -o " + path("ingested")), 0);
  auto log = formats::read_robot_log(path("ingested"));
  ASSERT_TRUE(log) << log.error().message;
  ASSERT_EQ(log->scans.size(), log_->scans.size());
  ASSERT_EQ(log->groundtruth.size(), log_->groundtruth.size());
  for (std::size_t i = 0; i < log->scans.size(); ++i) {
    const auto& a = log->scans[i];
    const auto& b = log_->scans[i];
    EXPECT_NEAR(a.t, b.t, 1e-9);
    EXPECT_NEAR(a.robot_pose.x, b.robot_pose.x, 1e-9);
    EXPECT_NEAR(a.robot_pose.yaw, b.robot_pose.yaw, 1e-9);
    EXPECT_NEAR(a.laser_pose.x, b.laser_pose.x, 1e-9);
    EXPECT_NEAR(a.start_angle, b.start_angle, 1e-6);
    ASSERT_EQ(a.ranges.size(), b.ranges.size());
    for (std::size_t k = 0; k < a.ranges.size(); ++k) {  // no return (0 or >= max_range) reads back as max_range
      if (!(b.ranges[k] > 0.0f) || b.ranges[k] >= b.max_range) EXPECT_EQ(a.ranges[k], float(a.max_range));
      else EXPECT_EQ(a.ranges[k], b.ranges[k]);
    }
  }
}

// A simulated run written as a bag and read back localizes exactly as the same run from its log
// folder: same seed, same updates, the same trajectory to far below a millimetre (the bag stores
// nanosecond stamps and quaternions, so the numbers differ in their last bits only).
TEST_F(RosbagCli, BagLocalizesExactlyAsTheLogFolder) {
  const std::string common = " --particles 300 --seed 4 --no-plots";
  ASSERT_EQ(texgrid("localize " + path("map.yaml") + " " + path("run") + common + " -o " + path("from_log")), 0);
  ASSERT_EQ(texgrid("localize " + path("map.yaml") + " " + path("run_bag") + " --reference-topic /ground_truth" + common +
                    " --bag-out " + path("estimate_bag") + " -o " + path("from_bag")),
            0);
  auto a = formats::read_tum(path("from_log") + "/trajectory_best.tum");
  auto b = formats::read_tum(path("from_bag") + "/trajectory_best.tum");
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->size(), b->size());
  ASSERT_GT(a->size(), 20u);
  double worst = 0.0;
  for (std::size_t i = 0; i < a->size(); ++i) {
    EXPECT_NEAR((*a)[i].t, (*b)[i].t, 1e-6);
    worst = std::max(worst, ((*a)[i].pose.translation() - (*b)[i].pose.translation()).norm());
  }
  EXPECT_LT(worst, 1e-6);
  std::ifstream s1(path("from_log") + "/summary.json"), s2(path("from_bag") + "/summary.json");
  const auto j1 = nlohmann::json::parse(s1), j2 = nlohmann::json::parse(s2);
  EXPECT_EQ(j1["updates"], j2["updates"]);
  EXPECT_EQ(j1["particles"], j2["particles"]);
  EXPECT_NEAR(j1["errors"]["best"]["mean_xy_m"].get<double>(), j2["errors"]["best"]["mean_xy_m"].get<double>(), 1e-6);
  EXPECT_LT(j2["errors"]["best"]["mean_xy_m"].get<double>(), 0.15);  // and it localized

  // --bag-out: one /amcl_pose per step, a /particlecloud per kept snapshot.
  auto estimate = formats::rosbag::open_bag(path("estimate_bag"));
  ASSERT_TRUE(estimate) << estimate.error().message;
  EXPECT_EQ((*estimate)->find_topic("/amcl_pose")->count, j2["steps"].get<std::size_t>());
  EXPECT_EQ((*estimate)->find_topic("/amcl_pose")->type, "geometry_msgs/msg/PoseWithCovarianceStamped");
  EXPECT_EQ((*estimate)->find_topic("/particlecloud")->type, "geometry_msgs/msg/PoseArray");
  EXPECT_GE((*estimate)->find_topic("/particlecloud")->count, 2u);
}

// `texgrid simulate --bag`: the robot run of a sample world as written by the simulator, localized from
// its log folder and from its bag, in a floor map made from the log. Positions come out bit for bit
// the same; stamps differ below a nanosecond (the bag stores integer nanoseconds).
TEST_F(RosbagCli, SimulateBagLocalizesAsItsLogFolder) {
  const std::string world = std::string(TEXGRID_SAMPLE_DATA) + "/worlds/lab.yaml";
  ASSERT_EQ(texgrid("simulate " + world + " --bag -o " + path("sim")), 0);
  auto bag = formats::rosbag::open_bag(path("sim") + "/robot_bag");
  ASSERT_TRUE(bag) << bag.error().message;
  auto log = formats::read_robot_log(path("sim") + "/robot");
  ASSERT_TRUE(log);
  EXPECT_EQ((*bag)->find_topic("/scan")->count, log->scans.size());
  EXPECT_EQ((*bag)->find_topic("/odom")->count, log->odometry.size());
  EXPECT_EQ((*bag)->find_topic("/ground_truth")->count, log->groundtruth.size());
  ASSERT_EQ(texgrid("floor --from-log " + path("sim") + "/robot -o " + path("sim_map")), 0);
  const std::string common = " --particles 300 --seed 3 --no-plots";
  ASSERT_EQ(texgrid("localize " + path("sim_map") + " " + path("sim") + "/robot" + common + " -o " + path("sim_a")), 0);
  ASSERT_EQ(texgrid("localize " + path("sim_map") + " " + path("sim") + "/robot_bag --reference-topic /ground_truth" + common +
                    " -o " + path("sim_b")),
            0);
  auto a = formats::read_tum(path("sim_a") + "/trajectory_best.tum");
  auto b = formats::read_tum(path("sim_b") + "/trajectory_best.tum");
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->size(), b->size());
  ASSERT_GE(a->size(), 10u);
  for (std::size_t i = 0; i < a->size(); ++i) {
    EXPECT_NEAR((*a)[i].t, (*b)[i].t, 1e-9);
    EXPECT_DOUBLE_EQ((*a)[i].pose.translation().x(), (*b)[i].pose.translation().x()) << i;
    EXPECT_DOUBLE_EQ((*a)[i].pose.translation().y(), (*b)[i].pose.translation().y()) << i;
  }
}

// Real bags end to end: the floor map drawn from one Neato run (ingested, its scans at their odometry
// poses), the other run of the same session (same odometry frame) localized in it from its bag. The
// estimate stays within centimetres of that run's odometry, the only reference there is
// (--reference-from-log).
TEST_F(RosbagCli, RealBagTracksInTheMapOfAnotherRun) {
  const fs::path bags = texgrid::testing::real_data("ros_bags/neato_ros1");
  if (!fs::exists(bags / "left_side.bag")) GTEST_SKIP() << bags << " absent";
  ASSERT_EQ(texgrid("ingest rosbag " + (bags / "left_side.bag").string() + " -o " + path("left")), 0);
  ASSERT_EQ(texgrid("floor --from-log " + path("left") + " -o " + path("left_map")), 0);
  ASSERT_EQ(texgrid("localize " + path("left_map") + " " + (bags / "right_side.bag").string() +
                    " --reference-from-log --particles 500 --seed 1 --no-plots -o " + path("right")),
            0);
  std::ifstream in(path("right") + "/summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_FALSE(j["odometry_degraded"].get<bool>());  // a bag's odometry is used as recorded
  EXPECT_GE(j["updates"].get<int>(), 20);
  EXPECT_LT(j["errors"]["best"]["mean_xy_m"].get<double>(), 0.12);
  EXPECT_LT(j["errors"]["best"]["max_xy_m"].get<double>(), 0.25);
}

TEST_F(RosbagCli, DamagedBagsAreExit2AndWriteNothing) {
  // A truncated ROS 1 bag and a rosbag2 folder whose database is cut in half.
  const std::string bag = testing::read_text(path("run_bag") + "/run_bag_0.db3");
  fs::create_directories(path("cut"));
  fs::copy_file(path("run_bag") + "/metadata.yaml", path("cut") + "/metadata.yaml");
  testing::write_text(path("cut") + "/run_bag_0.db3", bag.substr(0, bag.size() / 3));
  testing::write_text(path("short.bag"), "#ROSBAG V2.0\n\x10\x00");
  for (const std::string& input : {path("cut"), path("short.bag"), path("missing.bag")}) {
    EXPECT_EQ(texgrid("info " + input), 2) << input;
    EXPECT_EQ(texgrid("ingest rosbag " + input + " -o " + path("never")), 2) << input;
    EXPECT_EQ(texgrid("localize " + path("map.yaml") + " " + input + " -o " + path("never2")), 2) << input;
  }
  EXPECT_FALSE(fs::exists(path("never")));
  EXPECT_FALSE(fs::exists(path("never2")));
  // Asking for a topic the bag lacks, or of the wrong type.
  EXPECT_EQ(texgrid("ingest rosbag " + path("run_bag") + " --scan /nope -o " + path("never")), 2);
  EXPECT_EQ(texgrid("ingest rosbag " + path("run_bag") + " --scan /odom -o " + path("never")), 2);
  EXPECT_EQ(texgrid("ingest rosbag " + path("run_bag") + " --reference-topic /scan -o " + path("never")), 2);
  EXPECT_FALSE(fs::exists(path("never") + "/log.clf"));
  // --bag-out never replaces a folder that is not a bag.
  testing::write_text(path("keep") + "/notes.txt", "mine");
  EXPECT_EQ(texgrid("localize " + path("map.yaml") + " " + path("run") + " --particles 50 --no-plots --bag-out " +
                    path("keep") + " -o " + path("o_keep")),
            2);
  EXPECT_TRUE(fs::exists(path("keep") + "/notes.txt"));
  EXPECT_FALSE(fs::exists(path("o_keep") + "/summary.json"));  // refused before the run
}

}  // namespace
}  // namespace texgrid::localize
