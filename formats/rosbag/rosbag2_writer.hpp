#pragma once
// Writes a rosbag2 folder (sqlite3 storage, CDR messages, metadata.yaml version 5) that `ros2 bag
// play` and texgrid read. The folder appears whole or not at all: everything is written into a
// hidden sibling folder and renamed into place by close().
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "formats/status.hpp"

namespace texgrid::formats::rosbag {

class Rosbag2Writer {
 public:
  ~Rosbag2Writer();
  /// Starts a bag that close() moves to `dir`. An existing `dir` is replaced (by close()) only when it
  /// is a bag itself (metadata.yaml and storage files); anything else is kBadInput.
  static Result<std::unique_ptr<Rosbag2Writer>> create(const std::filesystem::path& dir);
  /// The check create() makes, for commands that want to fail before their long work.
  static Status check_destination(const std::filesystem::path& dir);
  /// Registers a topic (type as "sensor_msgs/msg/LaserScan"); returns its id for write().
  Result<int> add_topic(const std::string& name, const std::string& type);
  /// One CDR message received at `log_time_ns`.
  Status write(int topic, std::int64_t log_time_ns, const std::vector<std::uint8_t>& cdr);
  /// Commits the messages, writes metadata.yaml and moves the folder into place.
  Status close();

 private:
  struct Impl;
  explicit Rosbag2Writer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace texgrid::formats::rosbag
