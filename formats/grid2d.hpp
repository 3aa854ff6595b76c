#pragma once
// A 2D occupancy map on the floor plane, and ROS map_server's YAML + PGM format.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "formats/status.hpp"

namespace texgrid::formats {

enum class Cell : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

/// Row-major, row 0 at the *bottom* (smallest y), as in ROS nav_msgs/OccupancyGrid; the PGM is
/// flipped on write/read so it looks right in an image viewer.
struct Grid2D {
  int width = 0, height = 0;   ///< [cells]
  double resolution = 0.05;    ///< [m/cell]
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< world xy of cell (0,0)'s lower-left corner [m]
  std::vector<Cell> cells;     ///< width*height
  std::vector<float> occupancy_probability;  ///< optional, width*height in [0,1]; empty if absent

  bool in_bounds(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width && iy < height; }
  Cell at(int ix, int iy) const { return cells[static_cast<std::size_t>(iy) * width + ix]; }
  Cell& at(int ix, int iy) { return cells[static_cast<std::size_t>(iy) * width + ix]; }
  Eigen::Vector2i world_to_cell(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::floor((p.x() - origin.x()) / resolution)),
            static_cast<int>(std::floor((p.y() - origin.y()) / resolution))};
  }
  Eigen::Vector2d cell_center(int ix, int iy) const {
    return origin + resolution * Eigen::Vector2d(ix + 0.5, iy + 0.5);
  }
};

/// map_server fields (defaults as map_server's and the design's).
struct MapServerOptions {
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  bool scale_mode = false;  ///< write `mode: scale` from occupancy_probability instead of trinary
};

/// The floor map of a map folder (design.md MAPDIR/floor.yaml).
inline constexpr const char* kFloorYaml = "floor.yaml";
/// `yaml_or_dir` itself, or the folder's kFloorYaml when it is a folder.
std::filesystem::path floor_yaml(const std::filesystem::path& yaml_or_dir);

/// The image file a map_server YAML names, resolved as read_map_server (map_server_reader.hpp) resolves it (against the
/// YAML's folder); kBadInput when the YAML cannot be read or has no `image`.
Result<std::filesystem::path> map_server_image(const std::filesystem::path& yaml_path);
/// Writes `yaml_path` and the PGM beside it (`image` = file name of pgm_path), atomically.
Status write_map_server(const std::filesystem::path& yaml_path, const std::filesystem::path& pgm_path,
                        const Grid2D& grid, const MapServerOptions& options = {});

}  // namespace texgrid::formats
