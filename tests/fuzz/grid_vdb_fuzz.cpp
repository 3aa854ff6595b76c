// libFuzzer target: loading grid.vdb as texgrid loads a map (load_grid_file of the vdb backend).
#include "pipeline/grid/textured_grid.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = texgrid::fuzz::write_input("grid.vdb", data, size);
  (void)texgrid::pipeline::load_grid_file(texgrid::pipeline::Backend::kOpenVdb, file, texgrid::pipeline::GridConfig{});
  return 0;
}
