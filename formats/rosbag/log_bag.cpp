#include "formats/rosbag/log_bag.hpp"

#include <cmath>

#include "formats/rosbag/messages.hpp"
#include "formats/rosbag/rosbag2_writer.hpp"

namespace texgrid::formats::rosbag {
namespace {

std::int64_t to_ns(double t) { return std::llround(t * 1e9); }

PoseMsg pose_msg(const Pose2& p) {
  PoseMsg m;
  m.position = {p.x, p.y, 0.0};
  m.orientation = {0.0, 0.0, std::sin(0.5 * p.yaw), std::cos(0.5 * p.yaw)};
  return m;
}

PoseMsg pose_msg(const Pose3& T) {
  PoseMsg m;
  const Eigen::Quaterniond q(T.linear());
  m.position = {T.translation().x(), T.translation().y(), T.translation().z()};
  m.orientation = {q.x(), q.y(), q.z(), q.w()};
  return m;
}

LaserScanMsg scan_msg(const LaserScan& s, const std::string& frame) {
  LaserScanMsg m;
  m.header = {to_ns(s.t), frame};
  const std::size_t n = s.ranges.size();
  m.angle_min = static_cast<float>(s.start_angle);
  m.angle_increment = static_cast<float>(s.angular_resolution);
  m.angle_max = static_cast<float>(s.start_angle + s.angular_resolution * double(n > 0 ? n - 1 : 0));
  m.range_min = 0.0f;
  m.range_max = static_cast<float>(s.max_range);
  m.ranges = s.ranges;
  return m;
}

}  // namespace

Status write_robot_log_bag(const std::filesystem::path& dir, const RobotLog& log, const RunBagFrames& frames) {
  auto bag = Rosbag2Writer::create(dir);
  if (!bag) return bag.error();
  auto& w = **bag;
  auto scan_topic = w.add_topic("/scan", "sensor_msgs/msg/LaserScan");
  auto odom_topic = w.add_topic("/odom", "nav_msgs/msg/Odometry");
  auto tf_topic = w.add_topic("/tf", "tf2_msgs/msg/TFMessage");
  auto static_topic = w.add_topic("/tf_static", "tf2_msgs/msg/TFMessage");
  Result<int> truth_topic = 0;
  if (!log.groundtruth.empty()) truth_topic = w.add_topic("/ground_truth", "geometry_msgs/msg/PoseStamped");
  for (const auto* r : {&scan_topic, &odom_topic, &tf_topic, &static_topic, &truth_topic})
    if (!*r) return r->error();
  // The laser mount, constant over a texgrid run, as the recorder's first message.
  const double t0 = log.scans.empty() ? (log.odometry.empty() ? 0.0 : log.odometry.front().t)
                                      : std::min(log.scans.front().t, log.odometry.empty() ? log.scans.front().t : log.odometry.front().t);
  if (!log.scans.empty()) {
    const Pose2 mount = between(log.scans.front().laser_pose, log.scans.front().robot_pose);
    const PoseMsg p = pose_msg(mount);
    const TransformStampedMsg t{{to_ns(t0), frames.base}, frames.laser, p.position, p.orientation};
    if (auto st = w.write(*static_topic, to_ns(t0), encode_tf_message({t}, Wire::kCdr)); !st) return st;
  }
  // A log of scans alone (their robot_pose is the odometry) gets one odometry message per scan.
  std::vector<OdometryReading> odometry = log.odometry;
  if (odometry.empty())
    for (const auto& s : log.scans) odometry.push_back({s.t, s.robot_pose, 0.0, 0.0});
  // Odometry and scans in time order (ties: odometry first, as write_carmen).
  std::size_t i = 0, j = 0;
  while (i < odometry.size() || j < log.scans.size()) {
    const bool odom_next = j == log.scans.size() || (i < odometry.size() && odometry[i].t <= log.scans[j].t);
    if (odom_next) {
      const auto& o = odometry[i++];
      OdometryMsg m;
      m.header = {to_ns(o.t), frames.odom};
      m.child_frame_id = frames.base;
      m.pose = pose_msg(o.pose);
      m.linear.x = o.tv;
      m.angular.z = o.rv;
      if (auto st = w.write(*odom_topic, to_ns(o.t), encode_odometry(m, Wire::kCdr)); !st) return st;
      const TransformStampedMsg t{m.header, frames.base, m.pose.position, m.pose.orientation};
      if (auto st = w.write(*tf_topic, to_ns(o.t), encode_tf_message({t}, Wire::kCdr)); !st) return st;
    } else {
      const auto& s = log.scans[j++];
      if (auto st = w.write(*scan_topic, to_ns(s.t), encode_laser_scan(scan_msg(s, frames.laser), Wire::kCdr)); !st) return st;
    }
  }
  for (const auto& g : log.groundtruth) {
    PoseStampedMsg m;
    m.header = {to_ns(g.t), frames.map};
    m.pose = pose_msg(g.pose);
    if (auto st = w.write(*truth_topic, to_ns(g.t), encode_pose_stamped(m, Wire::kCdr, false)); !st) return st;
  }
  return w.close();
}

Status write_estimate_bag(const std::filesystem::path& dir, const std::vector<EstimateStep>& steps, const RunBagFrames& frames) {
  auto bag = Rosbag2Writer::create(dir);
  if (!bag) return bag.error();
  auto& w = **bag;
  auto pose_topic = w.add_topic("/amcl_pose", "geometry_msgs/msg/PoseWithCovarianceStamped");
  auto cloud_topic = w.add_topic("/particlecloud", "geometry_msgs/msg/PoseArray");
  if (!pose_topic) return pose_topic.error();
  if (!cloud_topic) return cloud_topic.error();
  // The (x, y, yaw) covariance in the 6 x 6 (x, y, z, roll, pitch, yaw) layout of PoseWithCovariance.
  constexpr int kIndex[3] = {0, 1, 5};
  for (const auto& s : steps) {
    PoseStampedMsg m;
    m.header = {to_ns(s.t), frames.map};
    m.pose = pose_msg(s.pose);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m.covariance[static_cast<std::size_t>(kIndex[r] * 6 + kIndex[c])] = s.covariance[r * 3 + c];
    if (auto st = w.write(*pose_topic, to_ns(s.t), encode_pose_stamped(m, Wire::kCdr, true)); !st) return st;
    if (s.particles.empty()) continue;
    PoseArrayMsg cloud;
    cloud.header = m.header;
    for (const auto& p : s.particles) cloud.poses.push_back(pose_msg(p));
    if (auto st = w.write(*cloud_topic, to_ns(s.t), encode_pose_array(cloud, Wire::kCdr)); !st) return st;
  }
  return w.close();
}

}  // namespace texgrid::formats::rosbag
