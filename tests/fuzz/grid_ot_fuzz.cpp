// libFuzzer target: loading grid.ot as texgrid loads a map (load_grid_file of the ot backend).
#include "pipeline/grid/textured_grid.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = texgrid::fuzz::write_input("grid.ot", data, size);
  texgrid::pipeline::GridConfig config;
  config.max_loaded_voxels = std::uint64_t{1} << 16;  // the real bound (2^26, ~1.5 GiB) is over the fuzzer's memory limit and slow
  (void)texgrid::pipeline::load_grid_file(texgrid::pipeline::Backend::kOctomap, file, config);
  return 0;
}
