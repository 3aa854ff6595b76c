#pragma once
// The map_server reader with the image decoder passed in: formats/grid2d.cpp decodes the YAML and
// the pixels, formats/image_file.cpp (texgrid::formats_image) passes OpenCV's image reader and so
// defines read_map_server (map_server_reader.hpp).
#include <filesystem>
#include <functional>

#include "formats/grid2d.hpp"
#include "formats/pgm.hpp"
#include "formats/status.hpp"

namespace texgrid::formats {

/// Reads an image file into gray (and alpha) pixels.
using GrayImageReader = std::function<Result<GrayImage>(const std::filesystem::path&)>;

/// read_map_server (map_server_reader.hpp) with `read_image` reading the image the YAML names.
Result<Grid2D> read_map_server_with(const std::filesystem::path& yaml_path, const GrayImageReader& read_image);

}  // namespace texgrid::formats
