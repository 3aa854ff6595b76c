// Reading order: the transform tree first (all of /tf and /tf_static), then odometry, then the scans,
// each interpolated against what came before; tf2 does the same lookups a live robot would.
#include "formats/rosbag/bag_log.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "formats/rosbag/messages.hpp"
#include "formats/rosbag/scan_conversion.hpp"

namespace texgrid::formats::rosbag {
namespace {

constexpr const char* kLaserScan = "sensor_msgs/LaserScan";
constexpr const char* kOdometry = "nav_msgs/Odometry";

bool is_type(const BagTopic& t, const char* type) { return canonical_type(t.type) == type; }

Pose3 to_pose3(const Vector3& p, const Quaternion& q) {
  Pose3 T = Pose3::Identity();
  T.translation() = Eigen::Vector3d(p.x, p.y, p.z);
  Eigen::Quaterniond r(q.w, q.x, q.y, q.z);
  if (r.norm() > 1e-9) T.linear() = r.normalized().toRotationMatrix();  // all-zero quaternions: identity
  return T;
}

Error message_error(const BagMessage& m, const Error& e) {
  return BadInput(fmt::format("{}: topic {}: {}", m.place, m.topic->name, e.message));
}

std::int64_t stamp_of(const Header& h, const BagMessage& m, const BagLogConfig& config) {
  return config.receive_time || h.stamp_ns == 0 ? m.log_time_ns : h.stamp_ns;
}

Result<const BagTopic*> topic_of_type(const Bag& bag, const std::string& asked, const char* preferred, const char* type,
                                      const char* option) {
  if (!asked.empty()) {
    const BagTopic* t = bag.find_topic(asked);
    if (!t) return BadInput(fmt::format("{}: {} {}: no such topic in the bag", bag.files().front().string(), option, asked));
    if (!is_type(*t, type))
      return BadInput(fmt::format("{}: {} {}: topic has type {}, {} expected", bag.files().front().string(), option, asked, t->type, type));
    return t;
  }
  if (const BagTopic* t = bag.find_topic(preferred); t && is_type(*t, type)) return t;
  const BagTopic* only = nullptr;
  std::size_t n = 0;
  for (const auto& t : bag.topics())
    if (is_type(t, type)) only = &t, ++n;
  if (n == 1) return only;
  return static_cast<const BagTopic*>(nullptr);
}

Status check_decodable(const Bag& bag, const BagTopic& t) {
  if (t.encoding == "cdr" || t.encoding == "ros1") return {};
  return BadInput(fmt::format("{}: topic {}: serialization '{}' is not read (cdr and ros1 are)", bag.files().front().string(),
                              t.name, t.encoding));
}

/// Odometry from an Odometry topic, as (stamp, T_odom_child) plus velocities.
Status read_odometry_topic(const Bag& bag, const BagTopic& topic, const BagLogConfig& config, const TfTree& tree,
                           BagLog& out) {
  std::string child;
  return bag.read({topic.name}, [&](const BagMessage& m) -> Status {
    auto odom = decode_odometry(m.data, m.topic->wire);
    if (!odom) return message_error(m, odom.error());
    if (child.empty()) {
      child = odom->child_frame_id;
      if (out.base_frame.empty()) out.base_frame = child.empty() ? std::string("base_link") : child;
    }
    const std::int64_t t = stamp_of(odom->header, m, config);
    Pose3 T_odom_base = to_pose3(odom->pose.position, odom->pose.orientation);
    if (!child.empty() && child != out.base_frame) {  // odometry of another frame than the base asked for
      auto T_child_base = tree.lookup(child, out.base_frame, t);
      if (!T_child_base) return message_error(m, T_child_base.error());
      T_odom_base = T_odom_base * *T_child_base;
    }
    OdometryReading r;
    r.t = double(t) * 1e-9;
    r.pose = to_pose2(T_odom_base);
    r.tv = odom->linear.x;
    r.rv = odom->angular.z;
    out.log.odometry.push_back(r);
    return {};
  });
}

/// Odometry from the odom -> base transform: one reading per stamp of its dynamic edges.
Status read_odometry_tf(const Bag& bag, const BagLogConfig& config, const TfTree& tree, BagLog& out) {
  if (out.base_frame.empty()) out.base_frame = tree.has_frame("base_footprint") ? "base_footprint" : "base_link";
  const std::string where = bag.files().front().string();
  const auto stamps = tree.dynamic_stamps(config.odom_frame, out.base_frame);
  if (stamps.empty())
    return BadInput(fmt::format("{}: --odom tf: no moving transform between '{}' and '{}' on /tf", where, config.odom_frame, out.base_frame));
  for (std::int64_t t : stamps) {
    auto T = tree.lookup(config.odom_frame, out.base_frame, t);
    if (!T) return BadInput(fmt::format("{}: --odom tf: {}", where, T.error().message));
    OdometryReading r;
    r.t = double(t) * 1e-9;
    r.pose = to_pose2(*T);
    if (!out.log.odometry.empty()) {  // velocities by finite differences
      const auto& prev = out.log.odometry.back();
      const double dt = r.t - prev.t;
      const Pose2 d = between(r.pose, prev.pose);
      if (dt > 0.0) r.tv = d.x / dt, r.rv = d.yaw / dt;
    }
    out.log.odometry.push_back(r);
  }
  return {};
}

Status read_scans(const Bag& bag, const BagTopic& topic, const BagLogConfig& config, const TfTree& tree, BagLog& out) {
  const double tolerance = config.tf.max_extrapolation_s;
  double delay_sum = 0.0;
  std::optional<Pose3> mount;
  Status st = bag.read({topic.name}, [&](const BagMessage& m) -> Status {
    auto msg = decode_laser_scan(m.data, m.topic->wire);
    if (!msg) return message_error(m, msg.error());
    ++out.scans_read;
    const std::int64_t stamp = stamp_of(msg->header, m, config);
    delay_sum += double(m.log_time_ns - stamp) * 1e-9;
    const double t = double(stamp) * 1e-9;
    if (out.laser_frame.empty()) out.laser_frame = msg->header.frame_id;
    Pose3 T_base_laser = Pose3::Identity();
    const std::string& laser = msg->header.frame_id;
    if (!laser.empty() && laser != out.base_frame && (tree.has_frame(laser) || tree.has_frame(out.base_frame))) {
      auto T = tree.lookup(out.base_frame, laser, stamp);
      if (!T) return message_error(m, Error{ErrorCode::kBadInput, "laser mount: " + T.error().message});
      T_base_laser = *T;
    }
    if (!mount) mount = T_base_laser;
    const auto& odo = out.log.odometry;
    if (odo.empty() || t < odo.front().t - tolerance || t > odo.back().t + tolerance) {
      ++out.scans_outside_odometry;
      return {};
    }
    ScanConversionStats stats;
    out.log.scans.push_back(convert_scan(*msg, T_base_laser, interpolate_odometry(odo, t), t, &stats));
    out.beams += stats.beams, out.no_return_beams += stats.no_return;
    return {};
  });
  if (!st) return st;
  if (out.scans_read > 0) out.mean_stamp_delay_s = delay_sum / double(out.scans_read);
  if (mount) out.laser_mount = to_pose2(*mount), out.laser_upside_down = is_upside_down(*mount);
  return {};
}

Status read_reference(const Bag& bag, const BagTopic& topic, const BagLogConfig& config, BagLog& out) {
  const std::string type = canonical_type(topic.type);
  const bool with_covariance = type == "geometry_msgs/PoseWithCovarianceStamped";
  if (!with_covariance && type != "geometry_msgs/PoseStamped")
    return BadInput(fmt::format("{}: --reference {}: type {}, PoseStamped or PoseWithCovarianceStamped expected",
                                bag.files().front().string(), topic.name, topic.type));
  return bag.read({topic.name}, [&](const BagMessage& m) -> Status {
    auto msg = decode_pose_stamped(m.data, m.topic->wire, with_covariance);
    if (!msg) return message_error(m, msg.error());
    out.log.groundtruth.push_back({double(stamp_of(msg->header, m, config)) * 1e-9,
                                   to_pose3(msg->pose.position, msg->pose.orientation)});
    return {};
  });
}

Status read_images(const Bag& bag, const BagTopic& topic, const BagLogConfig& config, BagLog& out) {
  const std::string type = canonical_type(topic.type);
  const bool compressed = type == "sensor_msgs/CompressedImage";
  if (!compressed && type != "sensor_msgs/Image")
    return BadInput(fmt::format("{}: --image {}: type {}, Image or CompressedImage expected", bag.files().front().string(),
                                topic.name, topic.type));
  return bag.read({topic.name}, [&](const BagMessage& m) -> Status {
    BagImage image;
    image.compressed = compressed;
    image.place = fmt::format("{}: topic {}", m.place, m.topic->name);
    Header header;
    if (compressed) {
      auto msg = decode_compressed_image(m.data, m.topic->wire);
      if (!msg) return message_error(m, msg.error());
      header = msg->header, image.encoding = msg->format, image.data = std::move(msg->data);
    } else {
      auto msg = decode_image(m.data, m.topic->wire);
      if (!msg) return message_error(m, msg.error());
      header = msg->header, image.encoding = msg->encoding, image.data = std::move(msg->data);
      image.width = msg->width, image.height = msg->height, image.step = msg->step, image.big_endian = msg->is_bigendian;
    }
    image.t = double(stamp_of(header, m, config)) * 1e-9;
    image.robot_pose = interpolate_odometry(out.log.odometry, image.t);
    out.images.push_back(std::move(image));
    return {};
  });
}

/// The CameraInfo beside an image topic: /cam/image_raw[/compressed] -> /cam/camera_info.
const BagTopic* camera_info_of(const Bag& bag, const std::string& image_topic) {
  std::string ns = image_topic;
  for (int up = 0; up < 2 && !ns.empty(); ++up) {
    ns = ns.substr(0, ns.rfind('/'));
    const BagTopic* t = bag.find_topic(ns + "/camera_info");
    if (t && canonical_type(t->type) == "sensor_msgs/CameraInfo") return t;
  }
  return nullptr;
}

Status read_camera_info(const Bag& bag, const BagTopic& topic, const TfTree& tree, BagLog& out) {
  std::optional<CameraInfoMsg> first;
  auto st = bag.read({topic.name}, [&](const BagMessage& m) -> Status {
    if (first) return {};
    auto info = decode_camera_info(m.data, m.topic->wire);
    if (!info) return message_error(m, info.error());
    first = std::move(info).value();
    return {};
  });
  if (!st) return st;
  if (!first || first->width == 0 || first->height == 0 || !(first->k[0] > 0.0)) return {};
  Pose3 T_base_optical = CameraConfig{}.T_base_camera();
  if (auto T = tree.lookup(out.base_frame, first->header.frame_id, first->header.stamp_ns); T) T_base_optical = *T;
  out.log.camera = camera_config(*first, T_base_optical);
  out.camera_info_source = topic.name;
  return {};
}

}  // namespace

CameraConfig camera_config(const CameraInfoMsg& info, const Pose3& T_base_optical) {
  CameraConfig c;
  c.width = static_cast<int>(info.width);
  c.height = static_cast<int>(info.height);
  c.hfov_deg = 2.0 * std::atan(0.5 * double(info.width) / info.k[0]) * 180.0 / M_PI;
  const Eigen::Vector3d forward = T_base_optical.linear().col(2);  // the optical axis in the base frame
  c.pitch_deg = std::asin(std::clamp(-forward.z(), -1.0, 1.0)) * 180.0 / M_PI;
  c.x_m = T_base_optical.translation().x();
  c.y_m = T_base_optical.translation().y();
  c.height_m = T_base_optical.translation().z();
  return c;
}

Result<TfTree> read_tf_tree(const Bag& bag, const TfTreeConfig& config) {
  TfTree tree(config);
  std::set<std::string> topics;
  for (const auto& t : bag.topics()) {
    const std::string type = canonical_type(t.type);
    if ((t.name == "/tf" || t.name == "/tf_static") && (type == "tf2_msgs/TFMessage" || type == "tf/tfMessage")) {
      if (auto st = check_decodable(bag, t); !st) return st.error();
      topics.insert(t.name);
    }
  }
  if (topics.empty()) return tree;
  auto st = bag.read(topics, [&](const BagMessage& m) -> Status {
    auto transforms = decode_tf_message(m.data, m.topic->wire);
    if (!transforms) return message_error(m, transforms.error());
    const bool is_static = m.topic->name == "/tf_static";
    for (const auto& t : *transforms) {
      const std::int64_t stamp = t.header.stamp_ns != 0 ? t.header.stamp_ns : m.log_time_ns;
      tree.add(t.header.frame_id, t.child_frame_id, stamp, to_pose3(t.translation, t.rotation), is_static);
    }
    return {};
  });
  if (!st) return st.error();
  return tree;
}

Result<BagLog> read_bag_log(const Bag& bag, const BagLogConfig& config) {
  const std::string where = bag.files().front().string();
  auto scan_topic = topic_of_type(bag, config.scan_topic, "/scan", kLaserScan, "--scan");
  if (!scan_topic) return scan_topic.error();
  if (!*scan_topic)
    return BadInput(fmt::format("{}: no single LaserScan topic to read (name one with --scan)", where));
  auto tree = read_tf_tree(bag, config.tf);
  if (!tree) return tree.error();
  BagLog out;
  out.scan_topic = (*scan_topic)->name;
  out.base_frame = config.base_frame;
  if (auto st = check_decodable(bag, **scan_topic); !st) return st.error();
  const BagTopic* odom_topic = nullptr;
  if (config.odom != "tf") {
    auto t = topic_of_type(bag, config.odom, "/odom", kOdometry, "--odom");
    if (!t) return t.error();
    odom_topic = *t;
  }
  if (odom_topic) {
    if (auto st = check_decodable(bag, *odom_topic); !st) return st.error();
    out.odom_source = odom_topic->name;
    if (auto st = read_odometry_topic(bag, *odom_topic, config, *tree, out); !st) return st.error();
  } else {
    out.odom_source = fmt::format("tf {} -> base", config.odom_frame);
    if (auto st = read_odometry_tf(bag, config, *tree, out); !st) return st.error();
  }
  std::stable_sort(out.log.odometry.begin(), out.log.odometry.end(),
                   [](const OdometryReading& a, const OdometryReading& b) { return a.t < b.t; });
  if (out.log.odometry.empty()) return BadInput(fmt::format("{}: {}: no odometry", where, out.odom_source));
  if (auto st = read_scans(bag, **scan_topic, config, *tree, out); !st) return st.error();
  std::stable_sort(out.log.scans.begin(), out.log.scans.end(), [](const LaserScan& a, const LaserScan& b) { return a.t < b.t; });
  if (!config.reference_topic.empty()) {
    const BagTopic* ref = bag.find_topic(config.reference_topic);
    if (!ref) return BadInput(fmt::format("{}: --reference {}: no such topic", where, config.reference_topic));
    if (auto st = read_reference(bag, *ref, config, out); !st) return st.error();
  }
  if (!config.image_topic.empty()) {
    const BagTopic* images = bag.find_topic(config.image_topic);
    if (!images) return BadInput(fmt::format("{}: --image {}: no such topic", where, config.image_topic));
    if (auto st = read_images(bag, *images, config, out); !st) return st.error();
    const BagTopic* info = config.camera_info_topic.empty() ? camera_info_of(bag, images->name)
                                                            : bag.find_topic(config.camera_info_topic);
    if (!config.camera_info_topic.empty() && (!info || canonical_type(info->type) != "sensor_msgs/CameraInfo"))
      return BadInput(fmt::format("{}: --camera-info {}: no CameraInfo topic of that name", where, config.camera_info_topic));
    if (info) {
      if (auto st = read_camera_info(bag, *info, *tree, out); !st) return st.error();
    }
  }
  return out;
}

}  // namespace texgrid::formats::rosbag
