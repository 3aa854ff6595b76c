// libFuzzer target: the camera.yaml reader.
#include <sstream>

#include "formats/camera_config.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)texgrid::formats::read_camera_config(texgrid::fuzz::write_input("camera.yaml", data, size));
  return 0;
}
