// libFuzzer target: the PLY reader (ascii, binary little/big endian).
#include <sstream>

#include "formats/ply.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(texgrid::fuzz::as_string(data, size));
  (void)texgrid::formats::read_ply(in, "fuzz.ply");
  return 0;
}
