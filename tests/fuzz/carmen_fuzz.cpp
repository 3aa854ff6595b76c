// libFuzzer target: the CARMEN log reader (FLASER, ROBOTLASER1, ODOM).
#include <sstream>

#include "formats/robot_log.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(texgrid::fuzz::as_string(data, size));
  (void)texgrid::formats::read_carmen(in, "fuzz.clf");
  return 0;
}
