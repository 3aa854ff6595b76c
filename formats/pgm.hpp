#pragma once
// Netpbm graymaps (PGM), written by hand as binary P5 and read as P5 or ASCII P2, for ROS map_server
// maps. Row 0 is the top of the image.
#include <cstdint>
#include <filesystem>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "formats/status.hpp"

namespace texgrid::formats {

/// 8-bit gray image, row-major, row 0 at the top; `alpha` empty or one entry per pixel (255 opaque).
struct GrayImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;
  std::vector<std::uint8_t> alpha;
};

/// Reads P5 (8 or 16 bit) or P2; samples are rescaled to 0..255 when maxval != 255.
/// Errors name `source` and the byte offset (header) or the sample index (body).
Result<GrayImage> read_pgm(std::istream& in, const std::string& source);
/// Binary P5, maxval 255.
void write_pgm(std::ostream& out, const GrayImage& image);

}  // namespace texgrid::formats
