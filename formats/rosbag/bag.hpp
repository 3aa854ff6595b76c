#pragma once
// A recorded ROS bag, whatever its container: rosbag2 folders (metadata.yaml + sqlite3 .db3 or
// .mcap files), a bare .db3 or .mcap file, or a ROS 1 .bag (format 2.0). No ROS installation needed.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "formats/rosbag/wire.hpp"
#include "formats/status.hpp"

namespace texgrid::formats::rosbag {

struct BagTopic {
  std::string name;           ///< "/scan"
  std::string type;           ///< as recorded ("sensor_msgs/msg/LaserScan" or "sensor_msgs/LaserScan")
  std::string encoding;       ///< "cdr" or "ros1" (texgrid decodes these), else as recorded
  Wire wire = Wire::kCdr;     ///< serialization of its messages when `encoding` is cdr or ros1
  std::uint64_t count = 0;    ///< messages, as the bag's index or metadata states it
};

struct BagMessage {
  const BagTopic* topic = nullptr;
  std::int64_t log_time_ns = 0;          ///< when the recorder received it [ns]
  std::span<const std::uint8_t> data;    ///< serialized message, valid during the callback only
  std::string place;                     ///< where it is in the file, for error messages
};

/// Called per message in receive-time order; an error stops the read and is returned.
using MessageVisitor = std::function<Status(const BagMessage&)>;

class Bag {
 public:
  virtual ~Bag() = default;
  virtual const std::vector<BagTopic>& topics() const = 0;
  /// Visits the messages of `topics` (all when empty) in receive-time order (ties: file order).
  /// Damaged data is kBadInput naming the file and the place (record offset, chunk, message index).
  virtual Status read(const std::set<std::string>& topics, const MessageVisitor& visit) const = 0;
  /// Files the bag consists of.
  virtual std::vector<std::filesystem::path> files() const = 0;
  const BagTopic* find_topic(const std::string& name) const;
  /// Start and end receive times over all messages [ns]; {0, 0} when empty.
  std::int64_t start_ns = 0, end_ns = 0;
};

/// Opens a rosbag2 folder, a .db3, a .mcap or a ROS 1 .bag (by content, not only by name); reads the
/// container's index or metadata, not the messages.
Result<std::unique_ptr<Bag>> open_bag(const std::filesystem::path& path);

/// Container readers (one file each: sqlite_bag.cpp, mcap_bag.cpp, ros1_bag.cpp, rosbag2_folder.cpp).
Result<std::unique_ptr<Bag>> open_sqlite_bag(const std::filesystem::path& db3);
Result<std::unique_ptr<Bag>> open_mcap_bag(const std::filesystem::path& mcap);
Result<std::unique_ptr<Bag>> open_ros1_bag(const std::filesystem::path& bag);
Result<std::unique_ptr<Bag>> open_rosbag2_folder(const std::filesystem::path& dir);
/// In-memory variants for the fuzz targets and tests; `name` stands for the file in errors.
Result<std::unique_ptr<Bag>> open_mcap_bytes(std::vector<std::uint8_t> bytes, const std::string& name);
Result<std::unique_ptr<Bag>> open_ros1_bytes(std::vector<std::uint8_t> bytes, const std::string& name);

/// The whole file, or kBadInput naming it.
Result<std::vector<std::uint8_t>> read_file_bytes(const std::filesystem::path& path);

}  // namespace texgrid::formats::rosbag
