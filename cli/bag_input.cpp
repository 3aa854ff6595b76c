#include "cli/bag_input.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "formats/rosbag/messages.hpp"

namespace texgrid::cli {
namespace fs = std::filesystem;
namespace rb = formats::rosbag;

bool is_bag_path(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return fs::is_regular_file(path / "metadata.yaml", ec);
  const std::string ext = path.extension().string();
  return ext == ".bag" || ext == ".mcap" || ext == ".db3";
}

Result<rb::BagLog> read_bag_run(const fs::path& path, const rb::BagLogConfig& config, std::vector<fs::path>* files) {
  auto bag = rb::open_bag(path);
  if (!bag) return bag.error();
  if (files) *files = (*bag)->files();
  auto run = rb::read_bag_log(**bag, config);
  if (!run) return run.error();
  spdlog::info("{}: {} scans from {} ({} beams, {:.0f}% no return), odometry from {} ({} readings), base '{}'",
               path.string(), run->log.scans.size(), run->scan_topic, run->beams,
               run->beams ? 100.0 * double(run->no_return_beams) / double(run->beams) : 0.0, run->odom_source,
               run->log.odometry.size(), run->base_frame);
  spdlog::info("laser '{}' mounted at x {:.3f} m, y {:.3f} m, yaw {:.1f} deg{}; scans received {:.3f} s after their stamp",
               run->laser_frame, run->laser_mount.x, run->laser_mount.y, run->laser_mount.yaw * 180.0 / M_PI,
               run->laser_upside_down ? " (upside down)" : "", run->mean_stamp_delay_s);
  if (run->scans_outside_odometry > 0)
    spdlog::warn("{}: {} of {} scans have no odometry within {} s and were dropped", path.string(), run->scans_outside_odometry,
                 run->scans_read, config.tf.max_extrapolation_s);
  if (run->log.scans.empty()) return BadInput(fmt::format("{}: no scan of {} lies within the odometry", path.string(), run->scan_topic));
  return run;
}

int run_bag_info(const std::string& path, bool json) {
  auto bag = rb::open_bag(path);
  if (!bag) return report(bag.error());
  auto tree = rb::read_tf_tree(**bag);
  if (!tree) return report(tree.error());
  const double duration = double((*bag)->end_ns - (*bag)->start_ns) * 1e-9;
  nlohmann::json j;
  j["file"] = path;
  j["format"] = "rosbag";
  j["storage_files"] = nlohmann::json::array();
  for (const auto& f : (*bag)->files()) j["storage_files"].push_back(f.string());
  j["start_s"] = double((*bag)->start_ns) * 1e-9;
  j["end_s"] = double((*bag)->end_ns) * 1e-9;
  j["duration_s"] = duration;
  std::uint64_t total = 0;
  j["topics"] = nlohmann::json::array();
  for (const auto& t : (*bag)->topics()) {
    j["topics"].push_back({{"name", t.name}, {"type", t.type}, {"serialization", t.encoding}, {"count", t.count}});
    total += t.count;
  }
  j["messages"] = total;
  j["frames"] = nlohmann::json::array();
  for (const auto& f : tree->frames())
    j["frames"].push_back({{"frame", f.frame}, {"parent", f.parent.empty() ? nlohmann::json(nullptr) : nlohmann::json(f.parent)},
                           {"static", f.is_static}, {"transforms", f.transforms}});
  if (json) {
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::string storage;
  for (const auto& f : (*bag)->files()) storage += (storage.empty() ? "" : ", ") + f.filename().string();
  std::cout << fmt::format("file:      {}\nformat:    ROS bag ({})\nduration:  {:.3f} s ({:.3f} .. {:.3f})\nmessages:  {}\ntopics:\n",
                           path, storage, duration, double((*bag)->start_ns) * 1e-9,
                           double((*bag)->end_ns) * 1e-9, total);
  for (const auto& t : (*bag)->topics()) std::cout << fmt::format("  {:<36} {:<40} {:>7}\n", t.name, t.type, t.count);
  std::cout << "frames (transform tree):\n";
  for (const auto& f : tree->frames()) {
    if (f.parent.empty()) std::cout << fmt::format("  {} (root)\n", f.frame);
    else std::cout << fmt::format("  {} <- {} ({}, {} transforms)\n", f.frame, f.parent, f.is_static ? "static" : "dynamic", f.transforms);
  }
  return 0;
}

}  // namespace texgrid::cli
