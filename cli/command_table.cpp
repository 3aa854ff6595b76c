#include "cli/command_table.hpp"

#include <array>
#include <string>

namespace texgrid::cli {
namespace {

constexpr std::array kCommands = {
    CommandInfo{"build", "Integrate registered colored scans into a textured occupancy grid (MAPDIR)"},
    CommandInfo{"calibrate-motion", "Fit a motion model's noise parameters to a log's odometry against reference poses"},
    CommandInfo{"convert", "Convert a point cloud between formats, optionally cropped and downsampled"},
    CommandInfo{"demo", "Simulate the lab and hallway, run the whole pipeline, write report.html"},
    CommandInfo{"disagreement", "Fig. 3 of the seed paper: sensor vs reference X-Y disagreement per particle count"},
    CommandInfo{"eval", "Compare a TUM trajectory with a reference: XY disagreement, ATE, heading"},
    CommandInfo{"floor", "2D floor map (map_server floor.yaml + floor.pgm, floor_color.png)"},
    CommandInfo{"floorline", "Floor-boundary pseudo-laser from one image; writes every stage"},
    CommandInfo{"info",
                "Format, point count, fields, color, bounds and centroid of a cloud "
                "(E57: scans, poses, images; LAS: header, offset, CRS); ROS bags: topics, counts, duration, frames",
                true},
    CommandInfo{"ingest", "Turn sensor recordings into a scan set (or a ROS bag into a robot log)"},
    CommandInfo{"localize", "Monte Carlo localization of a robot log in a floor map"},
    CommandInfo{"merge", "Combine the part files of a sharded build (build --shard) into the map one build gives"},
    CommandInfo{"mesh", "Mesh of a map's occupied voxels (.ply .obj .glb .stl), or their centres as a cloud"},
    CommandInfo{"plot", "Trajectories of several runs over the floor map, and their errors over time"},
    CommandInfo{"register", "Align scans into one frame (GICP/NDT/ICP, pose graph, targets)"},
    CommandInfo{"render", "The textured map as the robot's camera sees it from a pose"},
    CommandInfo{"run", "Run a staged pipeline: ingest, register, build, floor, mesh, localize, eval"},
    CommandInfo{"simulate",
                "Colored terrestrial scans, a robot run (laser, camera, odometry) "
                "and a mesh of a world described in YAML, with ground truth"},
};

}  // namespace

std::span<const CommandInfo> command_table() { return kCommands; }

const CommandInfo* find_command(std::string_view name) {
  for (const auto& command : kCommands) {
    if (command.name == name) return &command;
  }
  return nullptr;
}

std::string describe_command(std::string_view name) {
  const CommandInfo* command = find_command(name);
  return command ? std::string(command->description) : std::string();
}

}  // namespace texgrid::cli
