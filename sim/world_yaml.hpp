#pragma once
// World files (sample_data/worlds/*.yaml). Errors name the file, the line and the field:
// "lab.yaml: line 12: walls[3].from: expected a list of 2 numbers".
#include <filesystem>
#include <string>

#include "formats/status.hpp"
#include "sim/world.hpp"

namespace texgrid::sim {

/// Parses world YAML text; `source` names it in errors, image textures resolve against `base_dir`.
/// Checks that every material named exists and that the robot's waypoint loop keeps the robot
/// (radius `robot_radius_m`) clear of walls and furniture.
Result<World> parse_world(const std::string& text, const std::string& source,
                          const std::filesystem::path& base_dir, double robot_radius_m = 0.17);

/// Reads and parses a world file.
Result<World> load_world(const std::filesystem::path& path, double robot_radius_m = 0.17);

}  // namespace texgrid::sim
