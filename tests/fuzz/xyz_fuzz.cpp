// libFuzzer target: the ASCII XYZ / XYZRGB / PTS reader.
#include <sstream>

#include "formats/xyz.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(texgrid::fuzz::as_string(data, size));
  (void)texgrid::formats::read_xyz(in, "fuzz.xyz");
  return 0;
}
