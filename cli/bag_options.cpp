// The bag options alone, apart from the reading (bag_input.cpp), so that a program that only offers
// them (texgrid-ingest's rosbag mode, handed to texgrid-ingest-images) does not load the bag library.
#include "cli/bag_input.hpp"

namespace texgrid::cli {
namespace rb = formats::rosbag;

void add_bag_options(CLI::App* command, rb::BagLogConfig& config, bool with_image) {
  command->add_option("--scan", config.scan_topic, "LaserScan topic (default: /scan, or the only LaserScan topic)");
  command->add_option("--odom", config.odom, "Odometry topic, or 'tf' for the odom -> base transform (default: /odom, else tf)");
  command->add_option("--base-frame", config.base_frame,
                      "Robot base frame (default: the odometry's child_frame_id; from tf: base_footprint, else base_link)");
  command->add_option("--odom-frame", config.odom_frame, "Odometry frame of --odom tf")->capture_default_str();
  command->add_option("--reference-topic", config.reference_topic, "PoseStamped / PoseWithCovarianceStamped topic of reference poses");
  command->add_flag("--receive-time", config.receive_time, "Stamp messages by bag receive time, not header.stamp");
  if (with_image) {
    command->add_option("--image", config.image_topic, "Image or CompressedImage topic to write as camera frames");
    command->add_option("--camera-info", config.camera_info_topic,
                        "CameraInfo topic for camera.yaml (default: the image topic's sibling camera_info)");
  }
}

}  // namespace texgrid::cli
