// libFuzzer target: the CDR and ROS 1 message decoders. The first byte picks the wire (bit 0) and
// the message type (the rest); the remaining bytes are the serialized message.
#include "formats/rosbag/messages.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace rb = texgrid::formats::rosbag;
  if (size == 0) return 0;
  const rb::Wire wire = (data[0] & 1) ? rb::Wire::kRos1 : rb::Wire::kCdr;
  const std::span<const std::uint8_t> msg(data + 1, size - 1);
  switch ((data[0] >> 1) % 8) {
    case 0: (void)rb::decode_laser_scan(msg, wire); break;
    case 1: (void)rb::decode_odometry(msg, wire); break;
    case 2: (void)rb::decode_tf_message(msg, wire); break;
    case 3: (void)rb::decode_image(msg, wire); break;
    case 4: (void)rb::decode_compressed_image(msg, wire); break;
    case 5: (void)rb::decode_camera_info(msg, wire); break;
    case 6: (void)rb::decode_pose_stamped(msg, wire, false); break;
    default: (void)rb::decode_pose_stamped(msg, wire, true); break;
  }
  return 0;
}
