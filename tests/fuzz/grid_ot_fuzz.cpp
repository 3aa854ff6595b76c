// libFuzzer target: loading grid.ot as texgrid loads a map (load_grid_file of the ot backend).
#include "pipeline/grid/textured_grid.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = texgrid::fuzz::write_input("grid.ot", data, size);
  (void)texgrid::pipeline::load_grid_file(texgrid::pipeline::Backend::kOctomap, file, texgrid::pipeline::GridConfig{});
  return 0;
}
