// libFuzzer target: reading a part file as `texgrid merge` does (read_grid_part), then merging it.
#include "pipeline/grid/grid_part.hpp"
#include "pipeline/grid/grid_part_file.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = texgrid::fuzz::write_input("part.txgpart", data, size);
  auto part = texgrid::pipeline::read_grid_part(file);
  if (part) (void)texgrid::pipeline::merge_grid_parts({*part}, {file.string()});
  return 0;
}
