// libFuzzer target: the map_server image (PGM) reader, named by a valid YAML.
#include <sstream>

#include "formats/grid2d.hpp"
#include "formats/map_server_reader.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool yaml = [] {
    const std::string y = "image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    texgrid::fuzz::write_input("floor.yaml", reinterpret_cast<const std::uint8_t*>(y.data()), y.size());
    return true;
  }();
  (void)yaml;
  texgrid::fuzz::write_input("map.pgm", data, size);
  (void)texgrid::formats::read_map_server(texgrid::fuzz::scratch_dir() / "floor.yaml");
  return 0;
}
