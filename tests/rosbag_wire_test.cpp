// CDR (ROS 2) and ROS 1 serialization of the messages texgrid reads: byte layouts built by hand from
// the specifications, round trips, and damaged messages.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "formats/rosbag/messages.hpp"
#include "testing/rosbag_test_writers.hpp"

namespace texgrid::formats::rosbag {
namespace {

using ::testing::HasSubstr;
using testing::Bytes;
using testing::put;

void pad_to(Bytes& b, std::size_t alignment) {  // CDR: offsets count from the end of the 4-byte header
  while ((b.size() - 4) % alignment != 0) b.push_back(0);
}
void put_cdr_string(Bytes& b, const std::string& s) {
  pad_to(b, 4);
  put(b, static_cast<std::uint32_t>(s.size() + 1));
  put(b, s.data(), s.size());
  b.push_back(0);
}

// tf2_msgs/TFMessage with one transform, laid out by hand: the doubles after "odom\0" + "laser\0" need
// padding to 8, which a reader without alignment would misread.
TEST(RosbagWire, CdrTfMessageByHandWithAlignmentPadding) {
  Bytes b = {0x00, 0x01, 0x00, 0x00};  // CDR_LE
  put(b, std::uint32_t{1});            // one transform
  put(b, std::int32_t{7});             // stamp.sec
  put(b, std::uint32_t{500});          // stamp.nanosec
  put_cdr_string(b, "odom");
  put_cdr_string(b, "laser");
  pad_to(b, 8);
  EXPECT_EQ((b.size() - 4) % 8, 0u);
  for (double v : {1.5, -2.0, 0.25, 0.0, 0.0, 0.7071067811865476, 0.7071067811865476}) put(b, v);
  auto tf = decode_tf_message(b, Wire::kCdr);
  ASSERT_TRUE(tf) << tf.error().message;
  ASSERT_EQ(tf->size(), 1u);
  EXPECT_EQ((*tf)[0].header.stamp_ns, 7000000500);
  EXPECT_EQ((*tf)[0].header.frame_id, "odom");
  EXPECT_EQ((*tf)[0].child_frame_id, "laser");
  EXPECT_DOUBLE_EQ((*tf)[0].translation.x, 1.5);
  EXPECT_DOUBLE_EQ((*tf)[0].translation.z, 0.25);
  EXPECT_DOUBLE_EQ((*tf)[0].rotation.w, 0.7071067811865476);
  // The encoder lays it out byte for byte the same.
  TransformStampedMsg t = (*tf)[0];
  EXPECT_EQ(encode_tf_message({t}, Wire::kCdr), b);
}

TEST(RosbagWire, BigEndianCdrPoseStamped) {
  Bytes b = {0x00, 0x00, 0x00, 0x00};  // CDR_BE
  auto put_be = [&](auto v) {
    std::uint8_t raw[sizeof(v)];
    std::memcpy(raw, &v, sizeof(v));
    for (std::size_t i = sizeof(v); i-- > 0;) b.push_back(raw[i]);
  };
  put_be(std::int32_t{3}), put_be(std::uint32_t{4});
  put_be(std::uint32_t{4}), put(b, "map", 3), b.push_back(0);  // frame "map"
  pad_to(b, 8);
  for (double v : {1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0}) put_be(v);
  auto p = decode_pose_stamped(b, Wire::kCdr, false);
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_EQ(p->header.stamp_ns, 3000000004);
  EXPECT_EQ(p->header.frame_id, "map");
  EXPECT_DOUBLE_EQ(p->pose.position.y, 2.0);
  EXPECT_DOUBLE_EQ(p->pose.orientation.w, 1.0);
}

// ROS 1: a header with seq, strings without NUL, no padding.
TEST(RosbagWire, Ros1LaserScanByHand) {
  Bytes b;
  put(b, std::uint32_t{42});                  // seq
  put(b, std::uint32_t{10}), put(b, std::uint32_t{20});  // stamp
  put(b, std::uint32_t{5}), put(b, "laser", 5);
  for (float v : {-1.0f, 1.0f, 1.0f, 0.0f, 0.1f, 0.05f, 4.0f}) put(b, v);
  put(b, std::uint32_t{3});
  for (float v : {0.5f, 0.0f, INFINITY}) put(b, v);
  put(b, std::uint32_t{0});
  auto s = decode_laser_scan(b, Wire::kRos1);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->header.stamp_ns, 10000000020);
  EXPECT_EQ(s->header.frame_id, "laser");
  EXPECT_FLOAT_EQ(s->angle_min, -1.0f);
  EXPECT_FLOAT_EQ(s->range_max, 4.0f);
  ASSERT_EQ(s->ranges.size(), 3u);
  EXPECT_TRUE(std::isinf(s->ranges[2]));
  // Read as CDR the same bytes are no valid message.
  EXPECT_FALSE(decode_laser_scan(b, Wire::kCdr));
}

OdometryMsg sample_odometry() {
  OdometryMsg m;
  m.header = {1726965761464204563, "odom"};
  m.child_frame_id = "base_footprint";
  m.pose.position = {1.25, -0.5, 0.0};
  m.pose.orientation = {0.0, 0.0, std::sin(0.3), std::cos(0.3)};
  m.pose_covariance[0] = 0.01;
  m.linear.x = 0.2;
  m.angular.z = -0.1;
  return m;
}

class BothWires : public ::testing::TestWithParam<Wire> {};

TEST_P(BothWires, MessagesRoundTrip) {
  const Wire w = GetParam();
  LaserScanMsg scan;
  scan.header = {5000000001, "base_laser_link"};
  scan.angle_min = -3.14159f, scan.angle_max = 3.14159f, scan.angle_increment = 0.0174533f;
  scan.range_min = 0.02f, scan.range_max = 5.0f;
  scan.ranges = {1.0f, INFINITY, 0.0f, 2.5f};
  scan.intensities = {10.0f, 0.0f, 0.0f, 3.0f};
  auto s = decode_laser_scan(encode_laser_scan(scan, w), w);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->header.stamp_ns, scan.header.stamp_ns);
  EXPECT_EQ(s->header.frame_id, scan.header.frame_id);
  EXPECT_EQ(s->ranges.size(), 4u);
  EXPECT_FLOAT_EQ(s->ranges[3], 2.5f);
  EXPECT_FLOAT_EQ(s->intensities[0], 10.0f);

  const OdometryMsg odom = sample_odometry();
  auto o = decode_odometry(encode_odometry(odom, w), w);
  ASSERT_TRUE(o) << o.error().message;
  EXPECT_EQ(o->child_frame_id, "base_footprint");
  EXPECT_DOUBLE_EQ(o->pose.position.x, 1.25);
  EXPECT_DOUBLE_EQ(o->pose.orientation.z, std::sin(0.3));
  EXPECT_DOUBLE_EQ(o->pose_covariance[0], 0.01);
  EXPECT_DOUBLE_EQ(o->linear.x, 0.2);
  EXPECT_DOUBLE_EQ(o->angular.z, -0.1);

  PoseStampedMsg pose;
  pose.header = {7, "map"};
  pose.pose.position = {3, 4, 0};
  pose.covariance[35] = 0.5;
  auto p = decode_pose_stamped(encode_pose_stamped(pose, w, true), w, true);
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_DOUBLE_EQ(p->pose.position.y, 4.0);
  EXPECT_DOUBLE_EQ(p->covariance[35], 0.5);

  PoseArrayMsg cloud;
  cloud.header = {9, "map"};
  cloud.poses.resize(3);
  cloud.poses[2].position.x = 8.0;
  const Bytes cloud_bytes = encode_pose_array(cloud, w);
  WireReader in(cloud_bytes, w);
  if (w == Wire::kRos1) in.u32();  // seq
  in.u32(), in.u32();
  EXPECT_EQ(in.string(), "map");
  EXPECT_EQ(in.sequence_length(56), 3u);
  for (int i = 0; i < 14; ++i) in.f64();
  EXPECT_DOUBLE_EQ(in.f64(), 8.0);
  EXPECT_TRUE(in.ok()) << in.error();
}

TEST_P(BothWires, EveryTruncationIsAnErrorWithAByteOffset) {
  const Wire w = GetParam();
  const Bytes full = encode_odometry(sample_odometry(), w);
  for (std::size_t n = 0; n < full.size(); ++n) {
    const Bytes cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
    auto o = decode_odometry(cut, w);
    ASSERT_FALSE(o) << n << " of " << full.size() << " bytes decoded";
    EXPECT_THAT(o.error().message, HasSubstr("nav_msgs/Odometry"));
    EXPECT_THAT(o.error().message, ::testing::AnyOf(HasSubstr("byte"), HasSubstr("bytes")));
  }
}

TEST_P(BothWires, ACorruptedLengthFailsInsteadOfAllocating) {
  const Wire w = GetParam();
  LaserScanMsg scan;
  scan.header.frame_id = "l";
  scan.ranges = {1.0f, 2.0f};
  Bytes b = encode_laser_scan(scan, w);
  // The ranges length sits 8 bytes before the end (two floats), after which come the intensities' 4.
  const std::size_t at = b.size() - 4 - 8 - 4;
  const std::uint32_t huge = 0x7fffffff;
  std::memcpy(b.data() + at, &huge, 4);
  auto s = decode_laser_scan(b, w);
  ASSERT_FALSE(s);
  EXPECT_THAT(s.error().message, HasSubstr("does not fit"));
}

INSTANTIATE_TEST_SUITE_P(CdrAndRos1, BothWires, ::testing::Values(Wire::kCdr, Wire::kRos1));

TEST(RosbagWire, BadEncapsulationAndStringsAreErrors) {
  EXPECT_THAT(decode_odometry(Bytes{0x00, 0x02, 0x00, 0x00}, Wire::kCdr).error().message, HasSubstr("encapsulation"));
  EXPECT_THAT(decode_odometry(Bytes{0x00, 0x01}, Wire::kCdr).error().message, HasSubstr("too short"));
  Bytes b = {0x00, 0x01, 0x00, 0x00};
  put(b, std::uint32_t{0}), put(b, std::uint32_t{0});
  put(b, std::uint32_t{3}), put(b, "abc", 3);  // no NUL
  EXPECT_THAT(decode_pose_stamped(b, Wire::kCdr, false).error().message, HasSubstr("NUL"));
  EXPECT_EQ(canonical_type("sensor_msgs/msg/LaserScan"), "sensor_msgs/LaserScan");
  EXPECT_EQ(canonical_type("sensor_msgs/LaserScan"), "sensor_msgs/LaserScan");
}

}  // namespace
}  // namespace texgrid::formats::rosbag
