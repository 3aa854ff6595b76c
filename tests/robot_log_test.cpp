#include "formats/robot_log.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <sstream>

#include "testing/data_paths.hpp"
#include "testing/poses_fixtures.hpp"

namespace texgrid::formats {
namespace {

using ::testing::HasSubstr;

std::string flaser_line(int n, double range, double t) {
  std::string s = "FLASER " + std::to_string(n);
  for (int i = 0; i < n; ++i) s.append(" ").append(std::to_string(range + 0.01 * i));
  s.append(" 1.5 2.5 0.25 1.4 2.4 0.2 ").append(std::to_string(t)).append(" pippo ").append(std::to_string(t));
  return s.append("\n");
}

const char* kCarmen =
    "# message formats defined: PARAM SYNC ODOM FLASER\n"
    "PARAM robot_use_laser on nohost 0\n"
    "ODOM 0 0 0 0 0 0 1.0 pippo 1.0\n"
    "NEFF 27.6666 0 pippo 0\n"
    "SYNC 12 nohost 0\n"
    "RAWLASER1 0 -1.5 3.1 0.1 8 0.01 0 2 1 1 0 1.1 pippo 1.1\n"
    "ODOM 0.5 -0.25 0.1 0.3 0.05 0 2.0 pippo 2.0\n"
    "ROBOTLASER1 0 -0.785 1.57 0.785 8.0 0.01 0 3 1.5 2.5 8.0 2 10 20 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0 0 0 2.5 host 2.5\n";

TEST(Carmen, ReadsOdomRobotlaserAndFlaserSkippingOtherLines) {
  std::string text = kCarmen + flaser_line(181, 2.0, 3.0) + flaser_line(360, 1.0, 4.0) + flaser_line(180, 1.0, 5.0) +
                     flaser_line(17, 1.0, 6.0);
  std::istringstream in(text);
  auto log = read_carmen(in, "test.log");
  ASSERT_TRUE(log) << log.error().message;
  ASSERT_EQ(log->odometry.size(), 2u);
  EXPECT_DOUBLE_EQ(log->odometry[1].pose.x, 0.5);
  EXPECT_DOUBLE_EQ(log->odometry[1].pose.yaw, 0.1);
  EXPECT_DOUBLE_EQ(log->odometry[1].tv, 0.3);
  EXPECT_DOUBLE_EQ(log->odometry[1].t, 2.0);
  ASSERT_EQ(log->scans.size(), 5u);
  const LaserScan& rl = log->scans[0];
  EXPECT_DOUBLE_EQ(rl.start_angle, -0.785);
  EXPECT_DOUBLE_EQ(rl.angular_resolution, 0.785);
  EXPECT_DOUBLE_EQ(rl.max_range, 8.0);
  EXPECT_EQ(rl.ranges, (std::vector<float>{1.5f, 2.5f, 8.0f}));
  EXPECT_DOUBLE_EQ(rl.laser_pose.x, 0.1);
  EXPECT_DOUBLE_EQ(rl.robot_pose.yaw, 0.6);
  EXPECT_DOUBLE_EQ(rl.t, 2.5);
  // FLASER geometry as CARMEN's readlog.c: start -90 deg; 1 deg (180/181), 0.5 deg (360/361), else pi/(n-1)
  const LaserScan& f181 = log->scans[1];
  ASSERT_EQ(f181.ranges.size(), 181u);
  EXPECT_DOUBLE_EQ(f181.start_angle, -M_PI / 2);
  EXPECT_NEAR(f181.bearing(180), M_PI / 2, 1e-12);
  EXPECT_NEAR(f181.ranges[10], 2.1f, 1e-6);
  EXPECT_DOUBLE_EQ(f181.laser_pose.y, 2.5);
  EXPECT_DOUBLE_EQ(f181.robot_pose.x, 1.4);
  EXPECT_DOUBLE_EQ(f181.t, 3.0);
  EXPECT_NEAR(log->scans[2].angular_resolution, M_PI / 360, 1e-15);
  EXPECT_NEAR(log->scans[3].angular_resolution, M_PI / 180, 1e-15);
  EXPECT_NEAR(log->scans[4].angular_resolution, M_PI / 16, 1e-15);
  EXPECT_DOUBLE_EQ(f181.max_range, 80.0);  // no PARAM, no saturation: CARMEN's default
}

TEST(Carmen, FlaserMaxRangeFromParamOrSaturation) {
  std::string sat = flaser_line(3, 1.0, 1.0);
  sat.replace(sat.find(" 1.000000 "), 10, " 50 ");
  std::istringstream in(sat + flaser_line(3, 2.0, 2.0));
  auto log = read_carmen(in, "sat.log");
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_LT(log->scans[0].max_range, 50.0);  // 50 m readings are "no return"
  EXPECT_GT(log->scans[0].max_range, 49.9);
  std::istringstream with_param("PARAM robot_front_laser_max 80.99 nohost 0\n" + flaser_line(3, 1.0, 1.0));
  auto log2 = read_carmen(with_param, "param.log");
  ASSERT_TRUE(log2);
  EXPECT_DOUBLE_EQ(log2->scans[0].max_range, 80.99);
}

struct BadLine {
  std::string line, expect;
};
class CarmenBad : public ::testing::TestWithParam<BadLine> {};

TEST_P(CarmenBad, IsAnErrorNamingLineNumber) {
  std::istringstream in(std::string("# header\nODOM 0 0 0 0 0 0 1.0 pippo 1.0\n") + GetParam().line + "\n" + kCarmen);
  auto log = read_carmen(in, "bad.log");
  ASSERT_FALSE(log);
  EXPECT_EQ(log.error().code, ErrorCode::kBadInput);
  EXPECT_THAT(log.error().message, HasSubstr("bad.log: line 3: "));
  EXPECT_THAT(log.error().message, HasSubstr(GetParam().expect));
}

INSTANTIATE_TEST_SUITE_P(
    Lines, CarmenBad,
    ::testing::Values(BadLine{"ODOM 0 0 0 0 0 0 1.0 pippo", "ODOM: expected 10 tokens"},
                      BadLine{"ODOM 0 0 zero 0 0 0 1.0 pippo 1.0", "token 4 (pose): 'zero' is not a finite number"},
                      BadLine{"ODOM 0 0 0 nan 0 0 1.0 pippo 1.0", "(tv): 'nan'"},
                      BadLine{"FLASER 3 1 2 3 0 0 0 0 0 0 1.0 pippo", "FLASER: expected 14 tokens"},
                      BadLine{"FLASER 3 1 2 3 4 0 0 0 0 0 0 1.0 pippo 1.0", "expected 14 tokens"},
                      BadLine{"FLASER 3 1 2x 3 0 0 0 0 0 0 1.0 pippo 1.0", "(range): '2x'"},
                      BadLine{"FLASER -3 1 2 3", "(n): '-3' is not a count"},
                      BadLine{"FLASER 99999999999 1", "is not a count"},
                      BadLine{"FLASER", "expected 2 tokens"},
                      BadLine{"ROBOTLASER1 0 -1 2 1 8 0.01 0 2 1 1 0 0 0 0 0 0 0 0 0 0 0 0 1 h", "ROBOTLASER1: expected 26 tokens"},
                      BadLine{"ROBOTLASER1 0 -1 2 1 8 0.01 0 2 1 1 1 0 0 0 0 0 0 0 0 0 0 0 1 h 1", "expected 27 tokens"},
                      BadLine{"ROBOTLASER1 0 -1 two 1 8 0.01 0 2 1 1 0 0 0 0 0 0 0 0 0 0 0 0 1 h 1", "(field_of_view): 'two'"},
                      BadLine{"ROBOTLASER1 0 -1", "expected 9 tokens"}));

void write_gz(const std::filesystem::path& path, const std::string& text) {
  gzFile f = gzopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(gzwrite(f, text.data(), static_cast<unsigned>(text.size())), static_cast<int>(text.size()));
  gzclose(f);
}

TEST(Carmen, ReadsGzipAndPlainFilesAndLongLines) {
  testing::TempDir dir;
  const std::string text = kCarmen + flaser_line(8000, 1.0, 3.0);  // a line far longer than the 64 KiB read buffer
  write_gz(dir / "run.log.gz", text);
  testing::write_text(dir / "run.log", text);
  auto gz = read_carmen_file(dir / "run.log.gz");
  ASSERT_TRUE(gz) << gz.error().message;
  auto plain = read_robot_log(dir / "run.log");
  ASSERT_TRUE(plain) << plain.error().message;
  ASSERT_EQ(gz->scans.size(), 2u);
  EXPECT_EQ(gz->scans[1].ranges.size(), 8000u);
  EXPECT_EQ(gz->scans[1].ranges, plain->scans[1].ranges);
  EXPECT_EQ(plain->dir, dir.path());
  EXPECT_THAT(plain->files, ::testing::ElementsAre(dir / "run.log"));
}

TEST(Carmen, TruncatedGzipAndMissingFileAreErrors) {
  testing::TempDir dir;
  std::string text;
  for (int i = 0; i < 200; ++i) text += flaser_line(181, 1.0 + i, i);
  write_gz(dir / "full.gz", text);
  const std::string bytes = testing::read_text(dir / "full.gz");
  testing::write_text(dir / "cut.gz", bytes.substr(0, bytes.size() / 2));
  auto cut = read_carmen_file(dir / "cut.gz");
  ASSERT_FALSE(cut);
  EXPECT_THAT(cut.error().message, HasSubstr("cut.gz"));
  auto missing = read_robot_log(dir / "nope.log.gz");
  ASSERT_FALSE(missing);
  EXPECT_THAT(missing.error().message, HasSubstr("nope.log.gz"));
}

RobotLog sample_log() {
  RobotLog log;
  for (int i = 0; i < 5; ++i) log.odometry.push_back({0.1 * i, {0.2 * i, -0.1 * i, 0.05 * i}, 0.3, 0.01});
  for (int i = 0; i < 3; ++i) {
    LaserScan s;
    s.t = 0.15 + 0.1 * i;
    s.start_angle = -M_PI / 3;
    s.angular_resolution = M_PI / 180;
    s.max_range = 12.5;
    s.ranges = {1.25f, 3.0f / 7.0f, 12.5f, 0.1f * static_cast<float>(i)};
    s.laser_pose = {0.1 * i + 0.05, 0.2, 0.3};
    s.robot_pose = {0.1 * i, 0.2, 0.3};
    log.scans.push_back(s);
  }
  log.images.push_back({0.25, "images/000000.png", {}});
  log.camera = CameraConfig{};
  StampedPose gt;
  gt.t = 0.2;
  log.groundtruth.push_back(gt);
  return log;
}

TEST(RobotLog, DirectoryRoundTrip) {
  testing::TempDir dir;
  const RobotLog log = sample_log();
  testing::write_text(dir / "run/images/000000.png", "not really a png");
  ASSERT_TRUE(write_robot_log(dir / "run", log));
  for (const char* f : {"log.clf", "images.csv", "camera.yaml", "groundtruth.tum"})
    EXPECT_TRUE(std::filesystem::exists(dir / "run" / f)) << f;
  EXPECT_EQ(testing::read_text(dir / "run/images.csv"), "timestamp,file\n0.25,images/000000.png\n");
  // ROBOTLASER1 and ODOM lines interleaved in time order
  std::istringstream clf(testing::read_text(dir / "run/log.clf"));
  std::string line, types;
  while (std::getline(clf, line))
    if (line[0] != '#') types += line[0];
  EXPECT_EQ(types, "OORORORO");

  auto read = read_robot_log(dir / "run");
  ASSERT_TRUE(read) << read.error().message;
  ASSERT_EQ(read->odometry.size(), 5u);
  ASSERT_EQ(read->scans.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(read->scans[i].ranges, log.scans[i].ranges);
    EXPECT_DOUBLE_EQ(read->scans[i].t, log.scans[i].t);
    EXPECT_DOUBLE_EQ(read->scans[i].start_angle, log.scans[i].start_angle);
    EXPECT_DOUBLE_EQ(read->scans[i].angular_resolution, log.scans[i].angular_resolution);
    EXPECT_DOUBLE_EQ(read->scans[i].max_range, 12.5);
    EXPECT_DOUBLE_EQ(read->scans[i].laser_pose.x, log.scans[i].laser_pose.x);
  }
  EXPECT_DOUBLE_EQ(read->odometry[4].pose.y, -0.4);
  ASSERT_EQ(read->images.size(), 1u);
  EXPECT_EQ(read->images[0].file, std::filesystem::path("images/000000.png"));
  EXPECT_NEAR(read->images[0].robot_pose.x, 0.5, 1e-12);  // odometry interpolated at t = 0.25
  EXPECT_NEAR(read->images[0].robot_pose.yaw, 0.125, 1e-12);
  ASSERT_TRUE(read->camera.has_value());
  EXPECT_EQ(read->camera->width, log.camera->width);
  ASSERT_EQ(read->groundtruth.size(), 1u);
  EXPECT_EQ(read->dir, dir / "run");
  EXPECT_THAT(read->files, ::testing::ElementsAre(dir / "run/log.clf", dir / "run/camera.yaml", dir / "run/images.csv",
                                                  dir / "run/images/000000.png", dir / "run/groundtruth.tum"));
}

TEST(RobotLog, BadImagesCsvAndMissingLog) {
  testing::TempDir dir;
  ASSERT_TRUE(write_robot_log(dir / "run", sample_log()));  // images/000000.png not written
  auto missing_image = read_robot_log(dir / "run");
  ASSERT_FALSE(missing_image);
  EXPECT_THAT(missing_image.error().message, HasSubstr("images.csv: line 2: image 'images/000000.png' not found"));
  testing::write_text(dir / "run/images.csv", "timestamp,file\nsoon,images/a.png\n");
  auto bad_t = read_robot_log(dir / "run");
  ASSERT_FALSE(bad_t);
  EXPECT_THAT(bad_t.error().message, HasSubstr("images.csv: line 2: timestamp 'soon'"));
  std::filesystem::remove(dir / "run/log.clf");
  auto no_log = read_robot_log(dir / "run");
  ASSERT_FALSE(no_log);
  EXPECT_THAT(no_log.error().message, HasSubstr("log.clf"));
}

TEST(RobotLog, InterpolateOdometryWrapsYaw) {
  std::vector<OdometryReading> odo = {{0.0, {0, 0, 3.0}, 0, 0}, {1.0, {1, 2, -3.0}, 0, 0}};
  const Pose2 mid = interpolate_odometry(odo, 0.5);
  EXPECT_NEAR(mid.x, 0.5, 1e-12);
  EXPECT_NEAR(mid.y, 1.0, 1e-12);
  EXPECT_NEAR(std::abs(mid.yaw), M_PI, 1e-9);  // through pi, not through 0
  EXPECT_DOUBLE_EQ(interpolate_odometry(odo, -1.0).x, 0.0);
  EXPECT_DOUBLE_EQ(interpolate_odometry(odo, 9.0).x, 1.0);
}

// Real CARMEN logs of five buildings (Radish, SLAM-corrected); skipped when the data folder is absent.
struct RealLog {
  const char* file;
  std::size_t scans, beams, odometry;
  double max_range_m;
};
class RealCarmen : public ::testing::TestWithParam<RealLog> {};

TEST_P(RealCarmen, ParsesWithTheRightBeamCountsAndPlausibleRanges) {
  const std::filesystem::path path = texgrid::testing::real_data("carmen_corrected") / GetParam().file;
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  auto log = read_robot_log(path);
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_EQ(log->scans.size(), GetParam().scans);
  EXPECT_EQ(log->odometry.size(), GetParam().odometry);
  std::vector<float> valid;
  std::size_t total = 0;
  for (const auto& s : log->scans) {
    ASSERT_EQ(s.ranges.size(), GetParam().beams);
    EXPECT_NEAR(s.bearing(0), -M_PI / 2, 1e-12);
    EXPECT_LE(s.bearing(s.ranges.size() - 1), M_PI / 2 + 1e-12);
    EXPECT_GE(s.bearing(s.ranges.size() - 1), M_PI / 2 - M_PI / 180 - 1e-12);
    for (float r : s.ranges) {
      ASSERT_GE(r, 0.0f);
      if (r < s.max_range) valid.push_back(r);
    }
    total += s.ranges.size();
  }
  EXPECT_GT(valid.size(), total / 2) << "most beams hit something indoors";
  std::nth_element(valid.begin(), valid.begin() + valid.size() / 2, valid.end());
  const float median = valid[valid.size() / 2];
  EXPECT_GT(median, 0.5f);
  EXPECT_LT(median, 15.0f);
  const auto far = std::count_if(valid.begin(), valid.end(), [](float r) { return r > 40.0f; });
  EXPECT_LT(static_cast<double>(far), 0.01 * static_cast<double>(valid.size())) << "indoor returns are rarely beyond 40 m";
  // "no return" readings (50 m in ACES, 32.767 m in Orebro, 81.91 m in the others) are at or beyond max_range
  EXPECT_NEAR(log->scans.front().max_range, GetParam().max_range_m, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Buildings, RealCarmen,
                         ::testing::Values(RealLog{"aces-corrected.log.gz", 440, 180, 7814, 49.95},
                                           RealLog{"csail-corrected.log.gz", 406, 361, 2394, 50.0},
                                           RealLog{"freiburg-079-corrected.log.gz", 4791, 360, 9725, 80.99},
                                           RealLog{"freiburg-101-corrected.log.gz", 292, 360, 4569, 80.99},
                                           RealLog{"orebro-corrected.log.gz", 237, 181, 255, 32.73}));

}  // namespace
}  // namespace texgrid::formats
