// libFuzzer target: the motion.yaml reader, with the localizer's parameter and model names.
#include "formats/motion_yaml.hpp"
#include "localize/core/motion_noise.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)texgrid::formats::read_motion_yaml(texgrid::fuzz::write_input("motion.yaml", data, size),
                                           texgrid::localize::motion_parameter_names(),
                                           texgrid::localize::motion_model_names());
  return 0;
}
