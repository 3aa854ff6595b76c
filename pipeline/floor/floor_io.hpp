#pragma once
// Writes FloorMaps into a map folder. Every file is written atomically.
//   floor.yaml + floor.pgm            ROS map_server, mode trinary (0 occupied, 254 free, 205 unknown)
//   floor_prob.yaml + floor_prob.pgm  map_server mode scale: gray = (1 - P(occupied)) * 255, 205 unknown
//                                     (the band's belief as built, before floor_refine.hpp's clean-up)
//   slice.yaml + slice.pgm            the horizontal slice (only when FloorMaps has one)
//   floor_color.png                   top-down view: topmost voxel color shaded by height, scale bar
//                                     (gaps of the scan pattern filled, top_view_fill.hpp)
//   floor_height.png + .yaml          16-bit heights of the topmost voxels and the metres they encode
//   floor_height_view.png, floor_prob_view.png   the same for people, with colour scales (floor_views.hpp)
//   storeys.yaml                      a building's storeys: elevation, band and map folder of each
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

/// One storey as storeys.yaml lists it.
struct StoreyEntry {
  double elevation = 0.0;                 ///< [m] world z of the floor surface
  double band_min_z = 0.0, band_max_z = 0.0;  ///< [m] world z of the obstacle band of its map
  double from_z = 0.0, to_z = 0.0;        ///< [m] world z this storey owns (a pose there is on it)
  double area_m2 = 0.0;                   ///< [m^2] floor area seen
  std::string map;                        ///< its map_server YAML, relative to the storeys.yaml folder
};

inline constexpr const char* kStoreysYaml = "storeys.yaml";

/// Writes `path` atomically; kBadInput naming the file when it cannot.
Status write_storeys_yaml(const std::filesystem::path& path, const std::vector<StoreyEntry>& storeys);

/// Reads storeys.yaml; kBadInput naming the file, line and field when it is malformed.
Result<std::vector<StoreyEntry>> read_storeys_yaml(const std::filesystem::path& path);

}  // namespace texgrid::pipeline
