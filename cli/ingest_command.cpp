// texgrid ingest rgbd DIR -o SCANS.yaml [--depth-scale S] [--min-depth M] [--max-depth M] [--stride N]
//   [--voxel M]: a folder of color + 16-bit depth frames -> one colored PLY per frame + scans.yaml.
// texgrid ingest e57|ptx FILE -o SCANS.yaml [--voxel M]: one PLY per scan (cli/ingest_scans.cpp).
// texgrid ingest scans DIR -o SCANS.yaml: the point-cloud files of a folder, referenced where they
//   are, poses only where the files carry them (E57), for `register` to find the rest.
// texgrid ingest rosbag BAG -o LOGDIR: a robot log folder (cli/ingest_rosbag.cpp).
// This program (texgrid-ingest) runs the point-cloud modes with the formats library alone; it hands
// rgbd and rosbag, which read images, to texgrid-ingest-images (cli/ingest_images_command.cpp).
#include "cli/ingest_modes.hpp"
#include "cli/subcommand_exec.hpp"

namespace texgrid::cli {

Command add_ingest_command(CLI::App& app, const GlobalOptions& global) {
  // the same argv, run by the program beside this one; returns only when that cannot start
  return add_ingest_modes(app, global,
                          {[](const IngestRgbdOptions&, const GlobalOptions&) { return exec_sibling_program("ingest-images"); },
                           [](const IngestRosbagOptions&, const GlobalOptions&) { return exec_sibling_program("ingest-images"); }});
}

}  // namespace texgrid::cli
