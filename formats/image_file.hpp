#pragma once
// Image files through OpenCV's codecs: the library texgrid::formats_image, which also holds
// map_server_reader.hpp's read_map_server (a map's PGM or PNG) and rgbd_frames.hpp's readers. Only the programs
// that read images link it, so the others never load OpenCV's image codecs (about 140 shared
// objects with GDAL and its dependencies).
#include <filesystem>

#include "formats/pgm.hpp"
#include "formats/status.hpp"

namespace texgrid::formats {

/// .pgm through read_pgm; anything else (PNG, ...) through OpenCV, color averaged to gray, alpha kept.
Result<GrayImage> read_gray_image(const std::filesystem::path& path);

}  // namespace texgrid::formats
