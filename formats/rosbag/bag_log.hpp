#pragma once
// A ROS bag as texgrid's robot run: laser scans with the odometry interpolated at each scan's time
// and the laser's mount from the transform tree, odometry from an Odometry topic or from the
// odom -> base transform on /tf, reference poses from a PoseStamped / PoseWithCovarianceStamped topic,
// and camera frames (Image, CompressedImage) with their odometry poses.
#include <optional>
#include <string>
#include <vector>

#include "formats/robot_log.hpp"
#include "formats/rosbag/bag.hpp"
#include "formats/rosbag/messages.hpp"
#include "formats/rosbag/tf_tree.hpp"

namespace texgrid::formats::rosbag {

struct BagLogConfig {
  std::string scan_topic;       ///< "" : /scan if it is a LaserScan topic, else the only LaserScan topic
  std::string odom;             ///< Odometry topic, or "tf"; "": /odom if it is an Odometry topic, else tf
  std::string base_frame;       ///< "": the odometry's child_frame_id; from tf: base_footprint, else base_link
  std::string odom_frame = "odom";  ///< parent frame of the odometry read from tf
  std::string image_topic;      ///< "": no camera frames
  std::string camera_info_topic;  ///< "": the image topic's sibling camera_info, when the bag has it
  std::string reference_topic;  ///< "": none; a PoseStamped or PoseWithCovarianceStamped topic
  bool receive_time = false;    ///< stamp messages by their bag receive time instead of header.stamp
  TfTreeConfig tf;              ///< how far odometry and transforms are extrapolated
};

/// A camera message, undecoded; write_bag_image turns it into a PNG.
struct BagImage {
  double t = 0.0;
  Pose2 robot_pose;
  bool compressed = false;
  std::string encoding;  ///< Image: rgb8 | bgr8 | mono8 | 16UC1 | mono16; CompressedImage: its format
  std::uint32_t width = 0, height = 0, step = 0;
  bool big_endian = false;
  std::vector<std::uint8_t> data;
  std::string place;
};

struct BagLog {
  RobotLog log;                   ///< scans, odometry, reference (groundtruth) in seconds since the epoch
  std::vector<BagImage> images;   ///< camera frames, when an image topic was asked for
  std::string camera_info_source;  ///< the CameraInfo topic log.camera came from; "" none
  std::string scan_topic, odom_source, base_frame, laser_frame;
  Pose2 laser_mount;              ///< the laser in the base frame, floor-projected
  bool laser_upside_down = false;
  std::size_t scans_read = 0;
  std::size_t scans_outside_odometry = 0;  ///< dropped: no odometry within max_extrapolation_s
  std::size_t beams = 0, no_return_beams = 0;
  double mean_stamp_delay_s = 0.0;  ///< scans: receive time minus header stamp, averaged
};

/// texgrid's camera.yaml from a CameraInfo (size; hfov from fx: square pixels, centred principal point
/// assumed) and the optical frame's pose in the base frame (height, forward/left offset, pitch).
CameraConfig camera_config(const CameraInfoMsg& info, const Pose3& T_base_optical);

/// Reads what `config` asks for from `bag`. Bad topics or types, damaged messages and missing
/// transforms are kBadInput naming the bag, the topic and the message.
Result<BagLog> read_bag_log(const Bag& bag, const BagLogConfig& config = {});

/// The bag's whole transform tree (/tf and /tf_static); decoding errors name the message.
Result<TfTree> read_tf_tree(const Bag& bag, const TfTreeConfig& config = {});

/// Decodes a camera frame (rgb8, bgr8, mono8, 16UC1/mono16 depth; JPEG or PNG) and writes it as PNG.
Status write_bag_image(const BagImage& image, const std::filesystem::path& png);

}  // namespace texgrid::formats::rosbag
