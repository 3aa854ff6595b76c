#pragma once
// Reading a ROS map_server map (YAML + the PGM or PNG it names): part of texgrid::formats_image,
// since a PNG goes through OpenCV's codecs. Writing one (grid2d.hpp) needs no codec.
#include <filesystem>

#include "formats/grid2d.hpp"
#include "formats/status.hpp"

namespace texgrid::formats {

/// Reads map_server YAML + the PGM (or PNG) it names, trinary/scale/raw modes, negate honoured; an
/// origin yaw is applied by resampling onto an axis-aligned grid (nearest cell; outside: unknown).
Result<Grid2D> read_map_server(const std::filesystem::path& yaml_path);

}  // namespace texgrid::formats
