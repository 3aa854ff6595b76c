#pragma once
// `texgrid ingest`'s modes, defined once for the two programs that run them: texgrid-ingest runs the
// point-cloud modes (e57, ptx, scans) with the formats library alone; the image modes (rgbd, rosbag)
// need OpenCV's image codecs (and rgbd PCL), so texgrid-ingest hands them to texgrid-ingest-images,
// argv unchanged. Both parse the same options, so help and errors are the same, and each defines
// add_ingest_command (command.hpp) with its own image modes.
#include <string>

#include "cli/bag_input.hpp"
#include "cli/command.hpp"
#include "pipeline/register/rgbd_ingest.hpp"

namespace texgrid::cli {

struct IngestRgbdOptions {
  std::string dir, out;
  pipeline::RgbdIngestConfig config;
  int stride = 1;
  double voxel_m = 0.0;
};

/// What runs the image modes in this program.
struct IngestImageModes {
  int (*rgbd)(const IngestRgbdOptions&, const GlobalOptions&);
  int (*rosbag)(const IngestRosbagOptions&, const GlobalOptions&);
};

/// The `ingest` subcommand with every mode; `images` runs rgbd and rosbag.
Command add_ingest_modes(CLI::App& app, const GlobalOptions& global, IngestImageModes images);

}  // namespace texgrid::cli
