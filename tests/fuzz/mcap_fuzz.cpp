// libFuzzer target: the MCAP container (records, chunks none/zstd/lz4, summary and statistics).
#include "formats/rosbag/bag.hpp"
#include "tests/fuzz/fuzz_input.hpp"
#include "tests/fuzz/rosbag_fuzz_body.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto bag = texgrid::formats::rosbag::open_mcap_bytes(std::vector<std::uint8_t>(data, data + size), "fuzz.mcap");
  if (bag) texgrid::fuzz::exercise_bag(**bag);
  return 0;
}
