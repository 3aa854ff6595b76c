// libFuzzer target: the world-file reader of the simulator.
#include <sstream>

#include "sim/world_yaml.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)texgrid::sim::parse_world(texgrid::fuzz::as_string(data, size), "fuzz_world.yaml", texgrid::fuzz::scratch_dir());
  return 0;
}
