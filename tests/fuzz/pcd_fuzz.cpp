// libFuzzer target: the PCD reader (ascii, binary, binary_compressed).
#include <sstream>

#include "formats/pcd.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(texgrid::fuzz::as_string(data, size));
  (void)texgrid::formats::read_pcd(in, "fuzz.pcd");
  return 0;
}
