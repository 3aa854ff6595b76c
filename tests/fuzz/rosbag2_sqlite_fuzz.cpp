// libFuzzer target: rosbag2's sqlite3 storage (.db3) as texgrid reads it: tables, counts, messages.
#include "formats/rosbag/bag.hpp"
#include "tests/fuzz/fuzz_input.hpp"
#include "tests/fuzz/rosbag_fuzz_body.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = texgrid::fuzz::write_input("fuzz.db3", data, size);
  auto bag = texgrid::formats::rosbag::open_sqlite_bag(path);
  if (bag) texgrid::fuzz::exercise_bag(**bag);
  return 0;
}
