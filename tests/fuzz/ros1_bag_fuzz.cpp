// libFuzzer target: the ROS 1 bag 2.0 container (records, connections, chunks none/bz2/lz4, index).
#include "formats/rosbag/bag.hpp"
#include "tests/fuzz/fuzz_input.hpp"
#include "tests/fuzz/rosbag_fuzz_body.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto bag = texgrid::formats::rosbag::open_ros1_bytes(std::vector<std::uint8_t>(data, data + size), "fuzz.bag");
  if (bag) texgrid::fuzz::exercise_bag(**bag);
  return 0;
}
