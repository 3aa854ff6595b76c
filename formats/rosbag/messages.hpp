#pragma once
// The ROS messages texgrid reads from bags (and writes back), as plain structs, with one decoder per
// type written against WireReader, so CDR (ROS 2) and ROS 1 share it. Layouts follow the message
// definitions (sensor_msgs, nav_msgs, geometry_msgs, tf2_msgs); ROS 1 headers carry a `seq` first.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "formats/rosbag/wire.hpp"
#include "formats/status.hpp"

namespace texgrid::formats::rosbag {

struct Header {
  std::int64_t stamp_ns = 0;  ///< header.stamp [ns]
  std::string frame_id;
};

struct Vector3 {
  double x = 0, y = 0, z = 0;
};
struct Quaternion {
  double x = 0, y = 0, z = 0, w = 1;
};
struct PoseMsg {
  Vector3 position;
  Quaternion orientation;
};

struct LaserScanMsg {
  Header header;
  float angle_min = 0, angle_max = 0, angle_increment = 0, time_increment = 0, scan_time = 0;
  float range_min = 0, range_max = 0;
  std::vector<float> ranges, intensities;
};

struct OdometryMsg {
  Header header;
  std::string child_frame_id;
  PoseMsg pose;
  std::array<double, 36> pose_covariance{};
  Vector3 linear, angular;  ///< twist, in child_frame_id
};

struct TransformStampedMsg {
  Header header;
  std::string child_frame_id;
  Vector3 translation;
  Quaternion rotation;
};

struct ImageMsg {
  Header header;
  std::uint32_t height = 0, width = 0;
  std::string encoding;
  std::uint8_t is_bigendian = 0;
  std::uint32_t step = 0;
  std::vector<std::uint8_t> data;
};

struct CompressedImageMsg {
  Header header;
  std::string format;
  std::vector<std::uint8_t> data;
};

struct CameraInfoMsg {
  Header header;
  std::uint32_t height = 0, width = 0;
  std::string distortion_model;
  std::vector<double> d;
  std::array<double, 9> k{}, r{};
  std::array<double, 12> p{};
};

struct PoseStampedMsg {
  Header header;
  PoseMsg pose;
  std::array<double, 36> covariance{};  ///< zeros for PoseStamped
};

struct PoseArrayMsg {
  Header header;
  std::vector<PoseMsg> poses;
};

/// Decoders: the whole message, or kBadInput "TYPE: byte N: what". Trailing bytes are allowed (a
/// newer definition may append fields).
Result<LaserScanMsg> decode_laser_scan(std::span<const std::uint8_t> data, Wire wire);
Result<OdometryMsg> decode_odometry(std::span<const std::uint8_t> data, Wire wire);
Result<std::vector<TransformStampedMsg>> decode_tf_message(std::span<const std::uint8_t> data, Wire wire);
Result<ImageMsg> decode_image(std::span<const std::uint8_t> data, Wire wire);
Result<CompressedImageMsg> decode_compressed_image(std::span<const std::uint8_t> data, Wire wire);
Result<CameraInfoMsg> decode_camera_info(std::span<const std::uint8_t> data, Wire wire);
/// geometry_msgs/PoseStamped, or PoseWithCovarianceStamped when `with_covariance`.
Result<PoseStampedMsg> decode_pose_stamped(std::span<const std::uint8_t> data, Wire wire, bool with_covariance);

std::vector<std::uint8_t> encode_laser_scan(const LaserScanMsg& m, Wire wire);
std::vector<std::uint8_t> encode_odometry(const OdometryMsg& m, Wire wire);
std::vector<std::uint8_t> encode_tf_message(const std::vector<TransformStampedMsg>& m, Wire wire);
std::vector<std::uint8_t> encode_pose_stamped(const PoseStampedMsg& m, Wire wire, bool with_covariance);
std::vector<std::uint8_t> encode_pose_array(const PoseArrayMsg& m, Wire wire);
std::vector<std::uint8_t> encode_image(const ImageMsg& m, Wire wire);
std::vector<std::uint8_t> encode_camera_info(const CameraInfoMsg& m, Wire wire);

/// ROS 2 type names ("sensor_msgs/msg/LaserScan") and ROS 1 ones ("sensor_msgs/LaserScan") alike.
std::string canonical_type(const std::string& type);

}  // namespace texgrid::formats::rosbag
