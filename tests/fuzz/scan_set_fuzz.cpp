// libFuzzer target: the scans.yaml reader (with validation).
#include <sstream>

#include "formats/scan_set.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)texgrid::formats::read_scan_set(texgrid::fuzz::write_input("scans.yaml", data, size));
  return 0;
}
