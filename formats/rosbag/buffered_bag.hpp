#pragma once
// What the single-file containers (MCAP, ROS 1) share: the file in memory, a walk over every message
// in file order (chunks decompressed one at a time), and reading = walking, keeping the chosen
// topics' messages and visiting them in receive-time order.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "formats/rosbag/bag.hpp"

namespace texgrid::formats::rosbag {

/// One message met by a walk; `topic` indexes topics().
struct WalkedMessage {
  std::size_t topic = 0;
  std::int64_t log_time_ns = 0;
  std::span<const std::uint8_t> data;
  std::string place;
};

class BufferedBag : public Bag {
 public:
  BufferedBag(std::vector<std::uint8_t> bytes, std::string name) : bytes_(std::move(bytes)), name_(std::move(name)) {}
  const std::vector<BagTopic>& topics() const override { return topics_; }
  std::vector<std::filesystem::path> files() const override { return {name_}; }
  Status read(const std::set<std::string>& topics, const MessageVisitor& visit) const override;

 protected:
  /// Every message in file order; stops at (and returns) the first error of the file or the visitor.
  virtual Status walk(const std::function<Status(const WalkedMessage&)>& visit) const = 0;
  /// Walks once to count messages per topic and the time span (called by the openers).
  Status count_messages(std::vector<std::uint64_t>& counts);
  std::string where(std::size_t offset) const;  ///< "NAME: byte OFFSET"

  std::vector<std::uint8_t> bytes_;
  std::string name_;
  std::vector<BagTopic> topics_;
};

/// Opens a BufferedBag kind `B` (whose open() parses the container) over bytes in memory.
template <class B>
Result<std::unique_ptr<Bag>> open_buffered_bytes(std::vector<std::uint8_t> bytes, const std::string& name) {
  auto bag = std::make_unique<B>(std::move(bytes), name);
  if (auto st = bag->open(); !st) return st.error();
  return std::unique_ptr<Bag>(std::move(bag));
}

/// Reads `path` into memory and opens it as a BufferedBag kind `B`.
template <class B>
Result<std::unique_ptr<Bag>> open_buffered_file(const std::filesystem::path& path) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  return open_buffered_bytes<B>(std::move(bytes).value(), path.string());
}

}  // namespace texgrid::formats::rosbag
