#pragma once
// What `ingest rosbag`, `localize` and `info` share for ROS bags: the bag options and the reading.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

#include "cli/command.hpp"
#include "formats/robot_log.hpp"
#include "formats/rosbag/bag_log.hpp"

namespace texgrid::cli {

/// A rosbag2 folder (metadata.yaml), or a .bag / .mcap / .db3 file.
bool is_bag_path(const std::filesystem::path& path);

/// --scan, --odom, --base-frame, --reference, --receive-time; `with_image` adds --image (bag_options.cpp).
void add_bag_options(CLI::App* command, formats::rosbag::BagLogConfig& config, bool with_image);

/// Opens the bag and reads its robot run; logs what it found (topics, mount, dropped scans) on stderr.
Result<formats::rosbag::BagLog> read_bag_run(const std::filesystem::path& bag, const formats::rosbag::BagLogConfig& config,
                                             std::vector<std::filesystem::path>* files = nullptr);

struct IngestRosbagOptions {
  std::string bag, out_dir;
  formats::rosbag::BagLogConfig config;
};
/// `texgrid ingest rosbag BAG -o LOGDIR`: log.clf, groundtruth.tum (from --reference), images/ + images.csv.
int run_ingest_rosbag(const IngestRosbagOptions& o, const GlobalOptions& global);

/// `texgrid info BAG [--json]`: topics, types, counts, duration, transform tree frames.
int run_bag_info(const std::string& bag, bool json);

}  // namespace texgrid::cli
