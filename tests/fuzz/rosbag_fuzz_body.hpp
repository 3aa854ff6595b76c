#pragma once
// What the bag fuzz targets do with an opened bag: read every message and decode the types texgrid
// reads, then read it as a robot run, as `texgrid info` and `ingest rosbag` would.
#include "formats/rosbag/bag_log.hpp"
#include "formats/rosbag/messages.hpp"

namespace texgrid::fuzz {

inline void exercise_bag(const formats::rosbag::Bag& bag) {
  namespace rb = formats::rosbag;
  (void)bag.read({}, [](const rb::BagMessage& m) {
    const std::string type = rb::canonical_type(m.topic->type);
    if (type == "sensor_msgs/LaserScan") (void)rb::decode_laser_scan(m.data, m.topic->wire);
    else if (type == "nav_msgs/Odometry") (void)rb::decode_odometry(m.data, m.topic->wire);
    else if (type == "tf2_msgs/TFMessage") (void)rb::decode_tf_message(m.data, m.topic->wire);
    return Status{};
  });
  (void)rb::read_bag_log(bag);
}

}  // namespace texgrid::fuzz
