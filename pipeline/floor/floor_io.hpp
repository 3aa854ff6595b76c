#pragma once
// Writes FloorMaps into a map folder. Every file is written atomically.
//   floor.yaml + floor.pgm            ROS map_server, mode trinary (0 occupied, 254 free, 205 unknown)
//   floor_prob.yaml + floor_prob.pgm  map_server mode scale: gray = (1 - P(occupied)) * 255, 205 unknown
//                                     (the band's belief as built, before floor_refine.hpp's clean-up)
//   slice.yaml + slice.pgm            the horizontal slice (only when FloorMaps has one)
//   floor_color.png                   top-down view: topmost voxel color shaded by height, scale bar
//   floor_height.png + .yaml          16-bit heights of the topmost voxels and the metres they encode
//   floor_height_view.png, floor_prob_view.png   the same for people, with colour scales (floor_views.hpp)
#include <filesystem>
#include <string>
#include <vector>

#include "formats/status.hpp"
#include "pipeline/floor/floor_map.hpp"

namespace texgrid::pipeline {

/// Returns the file names written (relative to `mapdir`), or the first error (kBadInput naming the file).
Result<std::vector<std::string>> write_floor_maps(const std::filesystem::path& mapdir, const FloorMaps& maps);

/// How floor_height.png encodes metres: value 0 = no voxel, else z = offset + (value - 1) * scale.
struct HeightEncoding {
  double min_z = 0.0, max_z = 0.0;  ///< [m] world z range of the topmost voxel tops
  double offset = 0.0;              ///< [m] z of value 1
  double scale = 0.001;             ///< [m] per unit
};
HeightEncoding height_encoding(const TopView& top);

}  // namespace texgrid::pipeline
