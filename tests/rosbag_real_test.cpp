// The shared real robot bags (Neato runs as rosbag2 sqlite3 and ROS 1 bags) and the rosbag2 MCAP
// files: the counts their metadata or index states, scans and odometry aligned in time, and the laser
// mount applied (a wall drawn from many scans at their odometry poses stays straight). Skips when
// the shared data is absent.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <random>

#include "formats/rosbag/bag_log.hpp"
#include "formats/rosbag/messages.hpp"
#include "testing/data_paths.hpp"

namespace texgrid::formats::rosbag {
namespace {

namespace fs = std::filesystem;

fs::path bags() { return texgrid::testing::real_data("ros_bags"); }

std::unique_ptr<Bag> open_or_skip(const fs::path& relative) {
  const fs::path path = bags() / relative;
  if (!fs::exists(path)) return nullptr;
  auto bag = open_bag(path);
  EXPECT_TRUE(bag) << bag.error().message;
  return bag ? std::move(bag).value() : nullptr;
}

#define OPEN_OR_SKIP(var, relative)                                        \
  auto var = open_or_skip(relative);                                       \
  if (!var) GTEST_SKIP() << (bags() / (relative)).string() << " absent"

std::uint64_t count_of(const Bag& bag, const std::string& topic) {
  const BagTopic* t = bag.find_topic(topic);
  return t ? t->count : 0;
}

struct Counts {
  const char* bag;
  std::uint64_t scan, odom, tf, total;
};
class RealBagCounts : public ::testing::TestWithParam<Counts> {};

// rosbag2: metadata.yaml's counts (the opener checks every topic against the database); ROS 1: the
// chunk info records' counts (checked against the chunks). Totals as metadata.yaml's message_count.
TEST_P(RealBagCounts, AsTheMetadataOrIndexStates) {
  const auto& c = GetParam();
  OPEN_OR_SKIP(bag, c.bag);
  EXPECT_EQ(count_of(*bag, "/scan"), c.scan);
  EXPECT_EQ(count_of(*bag, "/odom"), c.odom);
  EXPECT_EQ(count_of(*bag, "/tf"), c.tf);
  std::uint64_t total = 0;
  for (const auto& t : bag->topics()) total += t.count;
  EXPECT_EQ(total, c.total);
  // Reading every message visits exactly that many, each LaserScan and Odometry decodable.
  std::uint64_t visited = 0, decoded = 0;
  auto st = bag->read({}, [&](const BagMessage& m) -> Status {
    ++visited;
    const std::string type = canonical_type(m.topic->type);
    if (type == "sensor_msgs/LaserScan") {
      auto s = decode_laser_scan(m.data, m.topic->wire);
      if (!s) return s.error();
      EXPECT_EQ(s->ranges.size(), 361u);
      ++decoded;
    } else if (type == "nav_msgs/Odometry") {
      auto o = decode_odometry(m.data, m.topic->wire);
      if (!o) return o.error();
      ++decoded;
    }
    return {};
  });
  ASSERT_TRUE(st) << st.error().message;
  EXPECT_EQ(visited, c.total);
  EXPECT_GE(decoded, c.scan + c.odom);
}

INSTANTIATE_TEST_SUITE_P(NeatoRuns, RealBagCounts,
                         ::testing::Values(Counts{"neato_ros2/drive_square", 185, 194, 585, 2091},
                                           Counts{"neato_ros2/finite-state-controller", 280, 301, 903, 3127},
                                           Counts{"neato_ros2/obstacle-avoider", 153, 166, 498, 1545},
                                           Counts{"neato_ros1/left_side.bag", 174, 260, 957, 2703},
                                           Counts{"neato_ros1/right_side.bag", 173, 260, 954, 2696}));

TEST(RealMcap, ChannelsAndCountsAsTheStatisticsRecordStates) {
  OPEN_OR_SKIP(cdr, "mcap_containers/cdr_test_0.mcap");
  EXPECT_EQ(count_of(*cdr, "/test_topic"), 3u);
  EXPECT_EQ(count_of(*cdr, "/array_topic"), 4u);
  EXPECT_EQ(cdr->find_topic("/test_topic")->type, "test_msgs/msg/BasicTypes");
  OPEN_OR_SKIP(talker, "mcap_containers/talker.mcap");  // zstd chunks
  EXPECT_EQ(count_of(*talker, "/topic"), 10u);
  EXPECT_EQ(count_of(*talker, "/rosout"), 10u);
  OPEN_OR_SKIP(wbag, "mcap_containers/wbag_0.mcap");  // zstd chunks, 8 channels
  ASSERT_EQ(wbag->topics().size(), 8u);
  std::uint64_t total = 0;
  for (const auto& t : wbag->topics()) total += t.count;
  EXPECT_EQ(total, 1246u);
  // std_msgs/String in CDR: one string; every message decodes.
  std::size_t strings = 0;
  ASSERT_TRUE(talker->read({"/topic"}, [&](const BagMessage& m) -> Status {
    WireReader in(m.data, Wire::kCdr);
    EXPECT_THAT(in.string(), ::testing::StartsWith("Hello, world!"));
    strings += in.ok();
    return {};
  }));
  EXPECT_EQ(strings, 10u);
}

// Per topic: what a full read visits is what the index or metadata stated.
TEST(RealBags, EveryTopicCountMatchesWhatIsRead) {
  for (const char* name : {"neato_ros2/finite-state-controller", "neato_ros2/obstacle-avoider", "neato_ros1/right_side.bag"}) {
    OPEN_OR_SKIP(bag, name);
    std::map<std::string, std::uint64_t> seen;
    ASSERT_TRUE(bag->read({}, [&](const BagMessage& m) {
      ++seen[m.topic->name];
      return Status{};
    }));
    for (const auto& t : bag->topics()) EXPECT_EQ(seen[t.name], t.count) << name << " " << t.name;
  }
}

class RealBagRun : public ::testing::TestWithParam<const char*> {};

// Scans and odometry line up in time: every scan lies within the odometry's span, scans and
// odometry increase in time, each scan's pose is the odometry interpolated at its stamp, and the
// header stamps are close to the receive times.
TEST_P(RealBagRun, ScansAndOdometryAlignInTime) {
  OPEN_OR_SKIP(bag, GetParam());
  auto run = read_bag_log(*bag);
  ASSERT_TRUE(run) << run.error().message;
  const auto& log = run->log;
  EXPECT_EQ(run->scans_read, count_of(*bag, "/scan"));
  EXPECT_EQ(log.scans.size(), run->scans_read);  // none dropped
  EXPECT_EQ(log.odometry.size(), count_of(*bag, "/odom"));
  for (std::size_t i = 1; i < log.scans.size(); ++i) EXPECT_GT(log.scans[i].t, log.scans[i - 1].t);
  for (std::size_t i = 1; i < log.odometry.size(); ++i) EXPECT_GE(log.odometry[i].t, log.odometry[i - 1].t);
  double max_gap = 0.0;
  for (const auto& s : log.scans) {
    EXPECT_GE(s.t, log.odometry.front().t - 0.2);
    EXPECT_LE(s.t, log.odometry.back().t + 0.2);
    const Pose2 p = interpolate_odometry(log.odometry, s.t);
    EXPECT_NEAR(s.robot_pose.x, p.x, 1e-12);
    EXPECT_NEAR(s.robot_pose.yaw, p.yaw, 1e-12);
    // nearest odometry reading: Neato odometry comes at ~5 Hz, scans at ~5 Hz
    double nearest = 1e9;
    for (const auto& o : log.odometry) nearest = std::min(nearest, std::abs(o.t - s.t));
    max_gap = std::max(max_gap, nearest);
  }
  EXPECT_LT(max_gap, 0.25);
  EXPECT_GE(run->mean_stamp_delay_s, 0.0);
  EXPECT_LT(run->mean_stamp_delay_s, 0.05);
  // The robot drove: odometry moved.
  const Pose2 d = between(log.odometry.back().pose, log.odometry.front().pose);
  double path = 0.0;
  for (std::size_t i = 1; i < log.odometry.size(); ++i)
    path += std::hypot(log.odometry[i].pose.x - log.odometry[i - 1].pose.x, log.odometry[i].pose.y - log.odometry[i - 1].pose.y);
  EXPECT_GT(path, 1.0) << "net " << std::hypot(d.x, d.y);
  // No return is 'inf' in the ROS 2 runs and 0 in the ROS 1 runs: either way it reads as max_range.
  EXPECT_GT(run->no_return_beams, run->beams / 10);
  for (const auto& s : log.scans)
    for (float r : s.ranges) ASSERT_TRUE(r > 0.0f && r <= s.max_range);
}

// The laser's mount from the transform tree: on these Neatos it sits behind the base centre, turned
// half a turn (ROS 2: /tf_static, the later of its two messages; ROS 1: base_link -> base_laser_link on /tf).
TEST_P(RealBagRun, LaserMountFromTheTransformTree) {
  OPEN_OR_SKIP(bag, GetParam());
  auto run = read_bag_log(*bag);
  ASSERT_TRUE(run) << run.error().message;
  const bool ros1 = std::string(GetParam()).find("ros1") != std::string::npos;
  EXPECT_EQ(run->laser_frame, "base_laser_link");
  EXPECT_EQ(run->base_frame, ros1 ? "base_link" : "base_footprint");
  EXPECT_NEAR(run->laser_mount.x, ros1 ? -0.1016 : -0.084, 2e-3);
  EXPECT_NEAR(run->laser_mount.y, 0.0, 1e-6);
  EXPECT_NEAR(std::abs(run->laser_mount.yaw), M_PI, 1e-3);
  EXPECT_FALSE(run->laser_upside_down);
  const auto& s = run->log.scans.front();
  const Pose2 mount = between(s.laser_pose, s.robot_pose);
  EXPECT_NEAR(mount.x, run->laser_mount.x, 1e-9);
}

// Odometry read from /odom and from the odom -> base transform on /tf agree at every scan.
TEST_P(RealBagRun, OdometryTopicAndTransformAgree) {
  OPEN_OR_SKIP(bag, GetParam());
  auto topic = read_bag_log(*bag);
  BagLogConfig tf;
  tf.odom = "tf";
  auto from_tf = read_bag_log(*bag, tf);
  ASSERT_TRUE(topic) << topic.error().message;
  ASSERT_TRUE(from_tf) << from_tf.error().message;
  ASSERT_EQ(topic->log.scans.size(), from_tf->log.scans.size());
  EXPECT_EQ(from_tf->base_frame, topic->base_frame);
  double worst = 0.0;
  for (std::size_t i = 0; i < topic->log.scans.size(); ++i) {
    const auto& a = topic->log.scans[i].robot_pose;
    const auto& b = from_tf->log.scans[i].robot_pose;
    worst = std::max(worst, std::hypot(a.x - b.x, a.y - b.y));
  }
  EXPECT_LT(worst, 0.02);
}

INSTANTIATE_TEST_SUITE_P(Neato, RealBagRun,
                         ::testing::Values("neato_ros2/drive_square", "neato_ros2/finite-state-controller",
                                           "neato_ros2/obstacle-avoider", "neato_ros1/left_side.bag",
                                           "neato_ros1/right_side.bag"));

// ---- a straight wall stays straight ----

std::vector<Eigen::Vector2d> hits(const LaserScan& s, const Pose2& mount) {
  const Pose2 laser = compose(s.robot_pose, mount);
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < s.ranges.size(); ++i) {
    if (s.ranges[i] >= s.max_range) continue;
    const double b = laser.yaw + s.bearing(i);
    out.emplace_back(laser.x + s.ranges[i] * std::cos(b), laser.y + s.ranges[i] * std::sin(b));
  }
  return out;
}

struct WallFit {
  std::size_t points = 0;
  double length = 0.0, rms = 0.0;
};

/// RANSAC (seeded) for the line with the most points within 2 cm in the first scan; then every
/// point of the scans [first, last] within 8 cm of it and along its extent, refit by PCA: the RMS of
/// their distances to that line.
WallFit wall_straightness(const std::vector<LaserScan>& scans, std::size_t first, std::size_t last, const Pose2& mount) {
  const auto seed_points = hits(scans[first], mount);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::size_t> pick(0, seed_points.size() - 1);
  Eigen::Vector2d p0 = Eigen::Vector2d::Zero(), n = Eigen::Vector2d::UnitY();
  std::size_t best = 0;
  for (int it = 0; it < 3000; ++it) {
    const auto& a = seed_points[pick(rng)];
    const auto& b = seed_points[pick(rng)];
    if ((b - a).norm() < 0.3) continue;
    const Eigen::Vector2d normal = Eigen::Vector2d(-(b - a).y(), (b - a).x()).normalized();
    std::size_t inliers = 0;
    for (const auto& p : seed_points) inliers += std::abs((p - a).dot(normal)) < 0.02;
    if (inliers > best) best = inliers, p0 = a, n = normal;
  }
  const Eigen::Vector2d t(n.y(), -n.x());
  double lo = 1e9, hi = -1e9;
  for (const auto& p : seed_points)
    if (std::abs((p - p0).dot(n)) < 0.02) lo = std::min(lo, (p - p0).dot(t)), hi = std::max(hi, (p - p0).dot(t));
  std::vector<Eigen::Vector2d> wall;
  for (std::size_t k = first; k <= last; ++k)
    for (const auto& p : hits(scans[k], mount))
      if (std::abs((p - p0).dot(n)) < 0.08 && (p - p0).dot(t) > lo && (p - p0).dot(t) < hi) wall.push_back(p);
  WallFit fit;
  fit.points = wall.size();
  fit.length = hi - lo;
  if (wall.size() < 3) return fit;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : wall) mean += p;
  mean /= double(wall.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : wall) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d normal = eig.eigenvectors().col(0);  // smallest eigenvalue
  double sum = 0.0;
  for (const auto& p : wall) sum += std::pow((p - mean).dot(normal), 2);
  fit.rms = std::sqrt(sum / double(wall.size()));
  return fit;
}

// left_side.bag, scans 60..110: the robot turns in place through ~210 degrees in front of a 3.5 m
// wall. With the mount from /tf the wall drawn from all 51 scans stays straight to ~1 cm; dropping the
// mount's 10 cm offset smears it as the laser circles the base. (Segments chosen by looking at the
// runs: docs/experiments.md.)
TEST(RealBagWall, StaysStraightWhileTurningInPlaceOnlyWithTheMount) {
  OPEN_OR_SKIP(bag, "neato_ros1/left_side.bag");
  auto run = read_bag_log(*bag);
  ASSERT_TRUE(run) << run.error().message;
  const auto& scans = run->log.scans;
  ASSERT_GT(scans.size(), 110u);
  const double turned = std::abs(wrap_angle(scans[110].robot_pose.yaw - scans[60].robot_pose.yaw));
  EXPECT_GT(turned, 2.0);  // about 3.6 rad, wrapped
  const WallFit mounted = wall_straightness(scans, 60, 110, run->laser_mount);
  const WallFit no_offset = wall_straightness(scans, 60, 110, {0.0, 0.0, run->laser_mount.yaw});
  EXPECT_GT(mounted.length, 2.0);
  EXPECT_GT(mounted.points, 3000u);
  EXPECT_LT(mounted.rms, 0.02) << mounted.points << " points";
  EXPECT_LT(mounted.rms, 0.7 * no_offset.rms) << "without the offset: " << no_offset.rms;
  std::printf("[ measured ] wall %.2f m, %zu points: RMS %.1f mm with the mount, %.1f mm without its offset (%zu points)\n",
              mounted.length, mounted.points, 1e3 * mounted.rms, 1e3 * no_offset.rms, no_offset.points);
}

// drive_square, scans 15..32: a 0.8 m straight drive of the ROS 2 run along a 1.7 m wall.
TEST(RealBagWall, StaysStraightOverAShortDrive) {
  OPEN_OR_SKIP(bag, "neato_ros2/drive_square");
  auto run = read_bag_log(*bag);
  ASSERT_TRUE(run) << run.error().message;
  const auto& scans = run->log.scans;
  const double driven = std::hypot(scans[32].robot_pose.x - scans[15].robot_pose.x, scans[32].robot_pose.y - scans[15].robot_pose.y);
  EXPECT_GT(driven, 0.5);
  const WallFit fit = wall_straightness(scans, 15, 32, run->laser_mount);
  EXPECT_GT(fit.length, 1.0);
  EXPECT_GT(fit.points, 1000u);
  EXPECT_LT(fit.rms, 0.03);
  std::printf("[ measured ] wall %.2f m, %zu points over %.2f m of driving: RMS %.1f mm\n", fit.length, fit.points, driven,
              1e3 * fit.rms);
}

}  // namespace
}  // namespace texgrid::formats::rosbag
