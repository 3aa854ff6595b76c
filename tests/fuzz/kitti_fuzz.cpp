// libFuzzer target: the KITTI trajectory reader.
#include <sstream>

#include "formats/trajectory.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(texgrid::fuzz::as_string(data, size));
  (void)texgrid::formats::read_kitti(in, "fuzz.txt");
  return 0;
}
