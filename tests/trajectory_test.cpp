#include "formats/trajectory.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "testing/poses_fixtures.hpp"

namespace texgrid::formats {
namespace {

using ::testing::HasSubstr;

Trajectory sample_trajectory() {
  Trajectory traj;
  for (int i = 0; i < 5; ++i) {
    StampedPose p;
    p.t = 1305031102.175304 + 0.1 * i;
    p.pose = Pose3::Identity();
    p.pose.linear() = (Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d(1, 1, 0).normalized()))
                          .toRotationMatrix();
    p.pose.translation() = Eigen::Vector3d(1.0 + i, -2.5 * i, 0.125 * i);
    traj.push_back(p);
  }
  return traj;
}

void expect_same(const Trajectory& a, const Trajectory& b, bool compare_time) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (compare_time) {
      EXPECT_DOUBLE_EQ(a[i].t, b[i].t);
    }
    EXPECT_TRUE(a[i].pose.isApprox(b[i].pose, 1e-12)) << "pose " << i;
  }
}

TEST(Tum, RoundTripThroughFile) {
  testing::TempDir dir;
  const auto traj = sample_trajectory();
  ASSERT_TRUE(write_tum(dir / "t.tum", traj));
  auto read = read_tum(dir / "t.tum");
  ASSERT_TRUE(read) << read.error().message;
  expect_same(traj, *read, true);
}

TEST(Tum, ParsesTumBenchmarkLinesWithCommentsAndNormalizes) {
  std::istringstream in("# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n"
                        "1305031102.1753 1.3405 0.6266 1.6575 0.6574 0.6126 -0.2949 -0.3248\n\n"
                        "1305031102.1863 1.3303 0.6256 1.6464 0.6579 0.6161 -0.2932 -0.3189\n");
  auto read = read_tum(in, "gt.tum");
  ASSERT_TRUE(read) << read.error().message;
  ASSERT_EQ(read->size(), 2u);
  EXPECT_DOUBLE_EQ((*read)[0].t, 1305031102.1753);
  EXPECT_NEAR((*read)[1].pose.translation().z(), 1.6464, 1e-12);
  const Eigen::Quaterniond q((*read)[0].pose.linear());
  EXPECT_NEAR(std::abs(q.w()), 0.3248 / Eigen::Vector4d(0.6574, 0.6126, 0.2949, 0.3248).norm(), 1e-9);
  EXPECT_NEAR((*read)[0].pose.linear().determinant(), 1.0, 1e-12);
}

TEST(Tum, WrongTokenCountNamesLine) {
  std::istringstream in("0 0 0 0 0 0 0 1\n1 0 0 0 0 0 1\n");
  auto read = read_tum(in, "bad.tum");
  ASSERT_FALSE(read);
  EXPECT_THAT(read.error().message, HasSubstr("bad.tum: line 2"));
  EXPECT_THAT(read.error().message, HasSubstr("found 7"));
  EXPECT_EQ(read.error().code, ErrorCode::kBadInput);
}

TEST(Tum, NonNumericTokenNamesField) {
  std::istringstream in("# c\n0 0 0 0 0 0 zero 1\n");
  auto read = read_tum(in, "bad.tum");
  ASSERT_FALSE(read);
  EXPECT_THAT(read.error().message, HasSubstr("line 2"));
  EXPECT_THAT(read.error().message, HasSubstr("qz"));
  EXPECT_THAT(read.error().message, HasSubstr("'zero'"));
}

TEST(Tum, NanAndTrailingGarbageAreErrors) {
  std::istringstream nan_in("0 nan 0 0 0 0 0 1\n");
  EXPECT_FALSE(read_tum(nan_in, "x.tum"));
  std::istringstream junk_in("0 1.5x 0 0 0 0 0 1\n");
  EXPECT_FALSE(read_tum(junk_in, "x.tum"));
}

TEST(Tum, QuaternionNotUnitIsAnError) {
  std::istringstream in("0 0 0 0 0 0 0 1\n1 0 0 0 0.5 0 0 0.5\n");
  auto read = read_tum(in, "q.tum");
  ASSERT_FALSE(read);
  EXPECT_THAT(read.error().message, HasSubstr("q.tum: line 2"));
  EXPECT_THAT(read.error().message, HasSubstr("norm 0.707"));
  std::istringstream zero("0 0 0 0 0 0 0 0\n");
  EXPECT_FALSE(read_tum(zero, "q.tum"));
}

TEST(Tum, MissingFileIsAnError) {
  auto read = read_tum(std::filesystem::path("/nonexistent/dir/traj.tum"));
  ASSERT_FALSE(read);
  EXPECT_THAT(read.error().message, HasSubstr("/nonexistent/dir/traj.tum"));
}

TEST(Tum, EmptyFileIsAnEmptyTrajectory) {
  std::istringstream in("# only a comment\n");
  auto read = read_tum(in, "e.tum");
  ASSERT_TRUE(read);
  EXPECT_TRUE(read->empty());
}

TEST(Kitti, RoundTripGivesLineIndexAsTime) {
  testing::TempDir dir;
  const auto traj = sample_trajectory();
  ASSERT_TRUE(write_kitti(dir / "poses.txt", traj));
  auto read = read_kitti(dir / "poses.txt");
  ASSERT_TRUE(read) << read.error().message;
  expect_same(traj, *read, false);
  for (std::size_t i = 0; i < read->size(); ++i) EXPECT_EQ((*read)[i].t, static_cast<double>(i));
}

TEST(Kitti, ParsesKittiOdometryLine) {
  std::istringstream in(
      "1.000000e+00 9.043680e-12 2.326809e-11 5.551115e-17 9.043683e-12 1.000000e+00 2.392370e-10 3.330669e-16 "
      "2.326810e-11 2.392370e-10 9.999999e-01 -4.440892e-16\n"
      "9.999978e-01 5.272628e-04 -2.066935e-03 -4.690294e-02 -5.296506e-04 9.999992e-01 -1.154865e-03 -2.839928e-02 "
      "2.066324e-03 1.155958e-03 9.999971e-01 8.586941e-01\n");
  auto read = read_kitti(in, "00.txt");
  ASSERT_TRUE(read) << read.error().message;
  ASSERT_EQ(read->size(), 2u);
  EXPECT_NEAR((*read)[1].pose.translation().z(), 0.8586941, 1e-12);
  EXPECT_NEAR((*read)[1].pose.linear()(0, 1), 5.272628e-04, 1e-6);
}

TEST(Kitti, BadRowsAreErrors) {
  std::istringstream short_in("1 0 0 0 0 1 0 0 0 0 1\n");
  auto a = read_kitti(short_in, "k.txt");
  ASSERT_FALSE(a);
  EXPECT_THAT(a.error().message, HasSubstr("k.txt: line 1: expected 12 numbers"));
  std::istringstream skew_in("1 0 0 0 0 1 0 0 0 0 1 0\n2 0 0 0 0 1 0 0 0 0 1 0\n");
  auto b = read_kitti(skew_in, "k.txt");
  ASSERT_FALSE(b);
  EXPECT_THAT(b.error().message, HasSubstr("line 2: rotation is not orthonormal"));
  std::istringstream mirror_in("-1 0 0 0 0 1 0 0 0 0 1 0\n");
  EXPECT_FALSE(read_kitti(mirror_in, "k.txt"));
}

}  // namespace
}  // namespace texgrid::formats
