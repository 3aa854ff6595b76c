// libFuzzer target: the map_server YAML reader (with a valid PGM beside it).
#include <sstream>

#include "formats/grid2d.hpp"
#include "formats/map_server_reader.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool pgm = [] {
    const std::string p = "P5\n4 3\n255\n" + std::string(12, char(254));
    texgrid::fuzz::write_input("map.pgm", reinterpret_cast<const std::uint8_t*>(p.data()), p.size());
    return true;
  }();
  (void)pgm;
  (void)texgrid::formats::read_map_server(texgrid::fuzz::write_input("floor.yaml", data, size));
  return 0;
}
