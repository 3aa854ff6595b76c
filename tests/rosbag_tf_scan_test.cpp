// The transform tree (static and dynamic edges, interpolation, chains through a common parent),
// scan conventions (reversed beams, upside-down lasers, inf / NaN / 0 / out-of-limits as no return,
// 360-degree scanners) and camera frames from Image and CompressedImage messages.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "formats/rosbag/bag_log.hpp"
#include "formats/rosbag/messages.hpp"
#include "formats/rosbag/rosbag2_writer.hpp"
#include "formats/rosbag/scan_conversion.hpp"
#include "formats/rosbag/tf_tree.hpp"
#include "testing/poses_fixtures.hpp"

namespace texgrid::formats::rosbag {
namespace {

using ::testing::HasSubstr;

Pose3 planar(double x, double y, double yaw, double z = 0.0) {
  Pose3 T = to_pose3({x, y, yaw});
  T.translation().z() = z;
  return T;
}

TEST(TfTree, InterpolatesDynamicEdgesAndChainsThroughTheCommonParent) {
  TfTree tree;
  tree.add("base_link", "laser", 0, planar(0.2, 0.0, M_PI, 0.3), true);
  tree.add("odom", "base_link", 1000000000, planar(0.0, 0.0, 0.0), false);
  tree.add("odom", "base_link", 3000000000, planar(2.0, 0.0, 1.0), false);
  tree.add("odom", "base_link", 2000000000, planar(1.0, 0.0, 0.4), false);  // out of order: kept sorted
  tree.add("base_link", "camera", 0, planar(0.0, 0.1, 0.0, 0.5), true);
  // Halfway between 2 s and 3 s: translation linear, rotation slerp.
  auto T = tree.lookup("odom", "base_link", 2500000000);
  ASSERT_TRUE(T) << T.error().message;
  EXPECT_NEAR(T->translation().x(), 1.5, 1e-12);
  EXPECT_NEAR(to_pose2(*T).yaw, 0.7, 1e-12);
  // odom <- laser through base_link.
  auto L = tree.lookup("odom", "laser", 2000000000);
  ASSERT_TRUE(L);
  const Pose2 laser = to_pose2(*L);
  EXPECT_NEAR(laser.x, 1.0 + 0.2 * std::cos(0.4), 1e-12);
  EXPECT_NEAR(laser.y, 0.2 * std::sin(0.4), 1e-12);
  EXPECT_NEAR(wrap_angle(laser.yaw - (0.4 + M_PI)), 0.0, 1e-12);
  EXPECT_NEAR(L->translation().z(), 0.3, 1e-12);
  // Between two children of base_link: camera <- laser.
  auto C = tree.lookup("camera", "laser", 0);
  ASSERT_TRUE(C);
  EXPECT_NEAR(C->translation().x(), 0.2, 1e-12);
  EXPECT_NEAR(C->translation().y(), -0.1, 1e-12);
  EXPECT_NEAR(C->translation().z(), -0.2, 1e-12);
  // Within the tolerance outside the span the edge holds its end; beyond, an error naming it.
  EXPECT_TRUE(tree.lookup("odom", "base_link", 3100000000));
  auto far = tree.lookup("odom", "base_link", 4000000000);
  ASSERT_FALSE(far);
  EXPECT_THAT(far.error().message, HasSubstr("odom -> base_link"));
  EXPECT_THAT(tree.lookup("odom", "map", 0).error().message, HasSubstr("'map' is in no transform"));
  tree.add("world", "map", 0, Pose3::Identity(), true);
  EXPECT_THAT(tree.lookup("odom", "map", 0).error().message, HasSubstr("separate transform trees"));
  EXPECT_EQ(tree.dynamic_stamps("odom", "laser"), (std::vector<std::int64_t>{1000000000, 2000000000, 3000000000}));
  EXPECT_EQ(tree.frames().size(), 6u);
}

TEST(TfTree, ALaterStaticTransformReplacesTheEarlier) {
  TfTree tree;
  tree.add("base_link", "laser", 0, planar(-0.10, 0.0, M_PI), true);
  tree.add("base_link", "laser", 5, planar(-0.08, 0.0, M_PI), true);
  EXPECT_NEAR(tree.lookup("base_link", "laser", 999999999999)->translation().x(), -0.08, 1e-12);
}

LaserScanMsg scan(float angle_min, float increment, std::vector<float> ranges) {
  LaserScanMsg m;
  m.angle_min = angle_min;
  m.angle_increment = increment;
  m.angle_max = angle_min + increment * float(ranges.size() - 1);
  m.range_min = 0.1f;
  m.range_max = 5.0f;
  m.ranges = std::move(ranges);
  return m;
}

/// Where beam i ends in the odometry frame.
Eigen::Vector2d end_point(const LaserScan& s, std::size_t i) {
  const double b = s.laser_pose.yaw + s.bearing(i);
  return {s.laser_pose.x + s.ranges[i] * std::cos(b), s.laser_pose.y + s.ranges[i] * std::sin(b)};
}

TEST(ScanConversion, NoReturnReadingsBecomeMaxRange) {
  const auto m = scan(-0.5f, 0.25f, {1.0f, INFINITY, NAN, 0.0f, 0.05f, 6.0f, 5.0f, 4.99f});
  ScanConversionStats stats;
  const LaserScan s = convert_scan(m, Pose3::Identity(), {}, 1.0, &stats);
  EXPECT_FLOAT_EQ(s.ranges[0], 1.0f);
  for (std::size_t i = 1; i <= 6; ++i) EXPECT_EQ(s.ranges[i], 5.0f) << i;  // inf, NaN, 0, < min, > max, = max
  EXPECT_FLOAT_EQ(s.ranges[7], 4.99f);
  EXPECT_EQ(stats.no_return, 6u);
  EXPECT_EQ(stats.beams, 8u);
  EXPECT_DOUBLE_EQ(s.max_range, 5.0);
}

// A negative angle_increment (clockwise scanners) and an upside-down laser both put the same wall
// point at the same place on the floor.
TEST(ScanConversion, ReversedBeamsAndUpsideDownMountsLandWhereTheyShould) {
  const Pose2 robot{1.0, 2.0, 0.3};
  // A beam at +0.5 rad in the laser frame, 2 m long, other beams no return.
  const LaserScanMsg ccw = scan(-0.5f, 0.5f, {INFINITY, INFINITY, 2.0f});
  const LaserScanMsg cw = scan(1.0f, -0.25f, {INFINITY, INFINITY, 2.0f, INFINITY, INFINITY});
  const Pose3 mount = planar(0.1, 0.05, 0.2, 0.3);
  const Eigen::Vector2d expected = [&] {
    const Pose2 laser = compose(robot, to_pose2(mount));
    return Eigen::Vector2d(laser.x + 2.0 * std::cos(laser.yaw + 0.5), laser.y + 2.0 * std::sin(laser.yaw + 0.5));
  }();
  const LaserScan a = convert_scan(ccw, mount, robot, 0.0);
  const LaserScan b = convert_scan(cw, mount, robot, 0.0);
  EXPECT_GT(b.angular_resolution, 0.0);  // stored increasing
  EXPECT_NEAR(b.start_angle, 0.0, 1e-6);
  EXPECT_EQ(b.ranges[2], 2.0f);
  EXPECT_LT((end_point(a, 2) - expected).norm(), 1e-6);
  EXPECT_LT((end_point(b, 2) - expected).norm(), 1e-6);
  // Upside down (rolled half a turn): the laser's +0.5 rad beam points to -0.5 rad on the floor.
  Pose3 flipped = mount;
  flipped.linear() = mount.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_TRUE(is_upside_down(flipped));
  const LaserScan c = convert_scan(ccw, flipped, robot, 0.0);
  const Pose2 laser = compose(robot, to_pose2(flipped));
  std::size_t hit = 0;
  for (std::size_t i = 0; i < c.ranges.size(); ++i)
    if (c.ranges[i] < c.max_range) hit = i;
  const Eigen::Vector2d mirrored(laser.x + 2.0 * std::cos(laser.yaw - 0.5), laser.y + 2.0 * std::sin(laser.yaw - 0.5));
  EXPECT_LT((end_point(c, hit) - mirrored).norm(), 1e-6);
}

TEST(ScanConversion, FullTurnScannersKeepEveryBeam) {
  std::vector<float> r(361, 3.0f);
  const auto m = scan(float(-M_PI), float(2.0 * M_PI / 360.0), r);
  const LaserScan s = convert_scan(m, Pose3::Identity(), {}, 0.0);
  ASSERT_EQ(s.ranges.size(), 361u);
  EXPECT_NEAR(s.bearing(360) - s.bearing(0), 2.0 * M_PI, 1e-5);
  // The first and the last beam look the same way.
  EXPECT_LT((end_point(s, 0) - end_point(s, 360)).norm(), 1e-5);
}

TEST(BagImage, RawEncodingsAndCompressedFramesBecomePngs) {
  testing::TempDir dir;
  BagImage rgb;
  rgb.encoding = "rgb8", rgb.width = 2, rgb.height = 1, rgb.step = 8;  // padded rows
  rgb.data = {255, 0, 0, 0, 0, 255, 9, 9};
  ASSERT_TRUE(write_bag_image(rgb, dir / "rgb.png"));
  const cv::Mat a = cv::imread((dir / "rgb.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(a.type(), CV_8UC3);
  EXPECT_EQ(a.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));  // red, in OpenCV's BGR
  EXPECT_EQ(a.at<cv::Vec3b>(0, 1), cv::Vec3b(255, 0, 0));
  BagImage depth;
  depth.encoding = "16UC1", depth.width = 2, depth.height = 1, depth.step = 4;
  depth.data = {0xe8, 0x03, 0x10, 0x27};  // 1000, 10000 mm little endian
  ASSERT_TRUE(write_bag_image(depth, dir / "depth.png"));
  const cv::Mat d = cv::imread((dir / "depth.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(d.type(), CV_16UC1);
  EXPECT_EQ(d.at<std::uint16_t>(0, 1), 10000);
  // CompressedImage: a PNG made by OpenCV goes through unchanged.
  std::vector<std::uint8_t> png;
  cv::imencode(".png", cv::Mat(2, 2, CV_8UC1, cv::Scalar(77)), png);
  BagImage compressed;
  compressed.compressed = true, compressed.encoding = "png", compressed.data = png;
  ASSERT_TRUE(write_bag_image(compressed, dir / "c.png"));
  EXPECT_EQ(cv::imread((dir / "c.png").string(), cv::IMREAD_UNCHANGED).at<std::uint8_t>(1, 1), 77);
  // Bad frames name the message.
  BagImage bad = rgb;
  bad.place = "bag: row 4";
  bad.step = 100;
  EXPECT_THAT(write_bag_image(bad, dir / "x.png").error().message, HasSubstr("bag: row 4"));
  bad = rgb, bad.encoding = "yuv422";
  EXPECT_THAT(write_bag_image(bad, dir / "x.png").error().message, HasSubstr("'yuv422' is not read"));
  compressed.data.resize(10);
  EXPECT_FALSE(write_bag_image(compressed, dir / "x.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

// A bag with a camera: Image frames get the odometry at their stamps, and camera.yaml comes from the
// sibling CameraInfo (size, hfov from fx) and the optical frame's mount on /tf_static.
TEST(BagCamera, FramesAndCameraYamlFromCameraInfoAndTheMount) {
  testing::TempDir dir;
  CameraConfig truth;
  truth.width = 4, truth.height = 2, truth.hfov_deg = 60.0, truth.pitch_deg = 10.0;
  truth.x_m = 0.05, truth.y_m = -0.02, truth.height_m = 0.3;
  {
    auto w = Rosbag2Writer::create(dir / "bag");
    ASSERT_TRUE(w);
    auto& b = **w;
    const int odom = *b.add_topic("/odom", "nav_msgs/msg/Odometry"), scan = *b.add_topic("/scan", "sensor_msgs/msg/LaserScan");
    const int tf = *b.add_topic("/tf_static", "tf2_msgs/msg/TFMessage");
    const int image = *b.add_topic("/camera/image_raw", "sensor_msgs/msg/Image");
    const int info = *b.add_topic("/camera/camera_info", "sensor_msgs/msg/CameraInfo");
    const Pose3 T = truth.T_base_camera();
    const Eigen::Quaterniond q(T.linear());
    TransformStampedMsg mount;
    mount.header.frame_id = "base_link";
    mount.child_frame_id = "camera_optical";
    mount.translation = {T.translation().x(), T.translation().y(), T.translation().z()};
    mount.rotation = {q.x(), q.y(), q.z(), q.w()};
    const std::vector<TransformStampedMsg> transforms = {mount};
    ASSERT_TRUE(b.write(tf, 0, encode_tf_message(transforms, Wire::kCdr)));
    for (int i = 0; i <= 10; ++i) {
      OdometryMsg o;
      o.header = {i * 100000000LL, "odom"};
      o.child_frame_id = "base_link";
      o.pose.position.x = 0.1 * i;
      ASSERT_TRUE(b.write(odom, o.header.stamp_ns, encode_odometry(o, Wire::kCdr)));
    }
    LaserScanMsg s;
    s.header = {500000000, "base_link"};
    s.range_max = 4.0f, s.angle_increment = 0.1f, s.ranges = {1.0f, 2.0f};
    ASSERT_TRUE(b.write(scan, s.header.stamp_ns, encode_laser_scan(s, Wire::kCdr)));
    CameraInfoMsg ci;
    ci.header = {0, "camera_optical"};
    ci.width = 4, ci.height = 2;
    ci.k = {truth.fx(), 0, 2, 0, truth.fx(), 1, 0, 0, 1};
    ASSERT_TRUE(b.write(info, 0, encode_camera_info(ci, Wire::kCdr)));
    ImageMsg im;
    im.header = {250000000, "camera_optical"};
    im.width = 4, im.height = 2, im.encoding = "mono8", im.step = 4;
    im.data = {0, 50, 100, 150, 200, 250, 255, 5};
    ASSERT_TRUE(b.write(image, im.header.stamp_ns, encode_image(im, Wire::kCdr)));
    ASSERT_TRUE(b.close());
  }
  auto bag = open_bag(dir / "bag");
  ASSERT_TRUE(bag) << bag.error().message;
  BagLogConfig config;
  config.image_topic = "/camera/image_raw";
  auto run = read_bag_log(**bag, config);
  ASSERT_TRUE(run) << run.error().message;
  ASSERT_EQ(run->images.size(), 1u);
  EXPECT_NEAR(run->images[0].robot_pose.x, 0.25, 1e-12);  // odometry interpolated at the frame's stamp
  EXPECT_EQ(run->camera_info_source, "/camera/camera_info");
  ASSERT_TRUE(run->log.camera);
  const CameraConfig& c = *run->log.camera;
  EXPECT_EQ(c.width, 4);
  EXPECT_NEAR(c.hfov_deg, 60.0, 1e-9);
  EXPECT_NEAR(c.pitch_deg, 10.0, 1e-9);
  EXPECT_NEAR(c.height_m, 0.3, 1e-12);
  EXPECT_NEAR(c.x_m, 0.05, 1e-12);
  EXPECT_NEAR(c.y_m, -0.02, 1e-12);
  ASSERT_TRUE(write_bag_image(run->images[0], dir / "f.png"));
  EXPECT_EQ(cv::imread((dir / "f.png").string(), cv::IMREAD_UNCHANGED).at<std::uint8_t>(1, 1), 250);
  // A topic of another type is refused, naming it.
  config.image_topic = "/odom";
  EXPECT_THAT(read_bag_log(**bag, config).error().message, HasSubstr("--image /odom"));
}

}  // namespace
}  // namespace texgrid::formats::rosbag
