// ROS 1 bag format 2.0 (wiki.ros.org/Bags/Format/2.0): "#ROSBAG V2.0\n", then records
// `header_len u32, header (fields: len u32, "name=value"), data_len u32, data`, little endian. The bag
// header's index_pos points at the connection and chunk info records; chunks (compression none, bz2
// or lz4) hold the connection and message data records. Chunk info records state the message count
// per connection; the walk over the chunks must agree with them.
#include <fmt/format.h>

#include <cstring>
#include <map>

#include "formats/rosbag/bag.hpp"
#include "formats/rosbag/buffered_bag.hpp"
#include "formats/rosbag/decompress.hpp"

namespace texgrid::formats::rosbag {
namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::size_t kMagicSize = sizeof(kMagic) - 1;
enum Op : std::uint8_t { kMessageData = 0x02, kBagHeader = 0x03, kIndexData = 0x04, kChunk = 0x05, kChunkInfo = 0x06, kConnection = 0x07 };

struct Record {
  std::size_t offset = 0;
  std::map<std::string, std::span<const std::uint8_t>> fields;
  std::span<const std::uint8_t> data;
  std::uint8_t op() const {
    const auto f = fields.find("op");
    return f != fields.end() && f->second.size() == 1 ? f->second[0] : 0;
  }
};

/// `name=value` fields of a record header or a connection header.
Status parse_fields(std::span<const std::uint8_t> header, std::map<std::string, std::span<const std::uint8_t>>& out,
                    const std::string& place) {
  WireReader in(header, Wire::kRos1);
  while (in.ok() && in.remaining() > 0) {
    const std::uint32_t len = in.u32();
    const auto field = in.raw(len);
    if (!in.ok()) return BadInput(fmt::format("{}: header field: {}", place, in.error()));
    const auto eq = std::find(field.begin(), field.end(), std::uint8_t('='));
    if (eq == field.end()) return BadInput(fmt::format("{}: header field without '='", place));
    const std::string name(field.begin(), eq);
    out[name] = field.subspan(static_cast<std::size_t>(eq - field.begin()) + 1);
  }
  return {};
}

template <class T>
Result<T> field_as(const Record& r, const char* name, const std::string& place) {
  const auto f = r.fields.find(name);
  if (f == r.fields.end()) return BadInput(fmt::format("{}: record without the '{}' field", place, name));
  if (f->second.size() != sizeof(T))
    return BadInput(fmt::format("{}: field '{}' has {} bytes, {} expected", place, name, f->second.size(), sizeof(T)));
  T v;
  std::memcpy(&v, f->second.data(), sizeof(T));
  return v;
}

std::string field_text(const std::map<std::string, std::span<const std::uint8_t>>& fields, const char* name) {
  const auto f = fields.find(name);
  return f == fields.end() ? std::string() : std::string(f->second.begin(), f->second.end());
}

/// Records of `data` from `begin` to `end`; `visit` returns false to stop.
template <class Where, class Visit>
Status for_each_record(std::span<const std::uint8_t> data, std::size_t begin, const Where& where, const Visit& visit) {
  std::size_t pos = begin;
  while (pos < data.size()) {
    WireReader in(data.subspan(pos), Wire::kRos1);
    Record r;
    r.offset = pos;
    const std::uint32_t header_len = in.u32();
    const auto header = in.raw(header_len);
    const std::uint32_t data_len = in.u32();
    r.data = in.raw(data_len);
    if (!in.ok()) return BadInput(fmt::format("{}: record truncated: {}", where(pos), in.error()));
    if (auto st = parse_fields(header, r.fields, where(pos)); !st) return st;
    pos += in.offset();
    Result<bool> go = visit(r);
    if (!go) return go.error();
    if (!*go) break;
  }
  return {};
}

class Ros1Bag : public BufferedBag {
 public:
  using BufferedBag::BufferedBag;
  Status open();

 protected:
  Status walk(const std::function<Status(const WalkedMessage&)>& visit) const override;

 private:
  Status add_connection(const Record& r, const std::string& place);
  std::map<std::uint32_t, std::size_t> connection_topic_;  ///< connection id -> topics_ index
  std::size_t index_pos_ = 0;
};

Status Ros1Bag::add_connection(const Record& r, const std::string& place) {
  auto conn = field_as<std::uint32_t>(r, "conn", place);
  if (!conn) return conn.error();
  const std::string topic = field_text(r.fields, "topic");
  std::map<std::string, std::span<const std::uint8_t>> header;
  if (auto st = parse_fields(r.data, header, place + " (connection header)"); !st) return st;
  if (connection_topic_.count(*conn)) return {};
  for (std::size_t i = 0; i < topics_.size(); ++i) {
    if (topics_[i].name == topic) {
      connection_topic_[*conn] = i;
      return {};
    }
  }
  BagTopic t;
  t.name = topic;
  t.type = field_text(header, "type");
  t.encoding = "ros1";
  t.wire = Wire::kRos1;
  connection_topic_[*conn] = topics_.size();
  topics_.push_back(std::move(t));
  return {};
}

Status Ros1Bag::walk(const std::function<Status(const WalkedMessage&)>& visit) const {
  const auto data = std::span<const std::uint8_t>(bytes_).first(index_pos_);
  std::size_t chunk_no = 0;
  auto at = [&](std::size_t off) { return where(off); };
  auto on_message = [&](const Record& m, const std::string& place) -> Status {
    auto conn = field_as<std::uint32_t>(m, "conn", place);
    if (!conn) return conn.error();
    auto time = field_as<std::uint64_t>(m, "time", place);
    if (!time) return time.error();
    const auto topic = connection_topic_.find(*conn);
    if (topic == connection_topic_.end()) return BadInput(fmt::format("{}: message on unknown connection {}", place, *conn));
    const std::int64_t ns = std::int64_t(*time & 0xffffffffu) * 1000000000 + std::int64_t(*time >> 32);
    return visit({topic->second, ns, m.data, place});
  };
  return for_each_record(data, kMagicSize, at, [&](const Record& r) -> Result<bool> {
    if (r.op() == kMessageData) {
      if (auto st = on_message(r, at(r.offset)); !st) return st.error();
      return true;
    }
    if (r.op() != kChunk) return true;
    const std::string chunk_place = fmt::format("{} (chunk {})", at(r.offset), chunk_no++);
    const std::string compression = field_text(r.fields, "compression");
    auto size = field_as<std::uint32_t>(r, "size", chunk_place);
    if (!size) return size.error();
    auto records = decompress(r.data, compression, *size);
    if (!records) return BadInput(fmt::format("{}: {}", chunk_place, records.error().message));
    std::size_t message_no = 0;
    auto inside = [&](std::size_t off) { return fmt::format("{}, byte {} inside", chunk_place, off); };
    auto st = for_each_record(*records, 0, inside, [&](const Record& c) -> Result<bool> {
      if (c.op() != kMessageData) return true;
      if (auto s = on_message(c, fmt::format("{} (message {})", inside(c.offset), message_no++)); !s) return s.error();
      return true;
    });
    if (!st) return st.error();
    return true;
  });
}

Status Ros1Bag::open() {
  if (bytes_.size() < kMagicSize || std::memcmp(bytes_.data(), kMagic, kMagicSize) != 0) {
    const bool other_version = bytes_.size() >= 9 && std::memcmp(bytes_.data(), "#ROSBAG V", 9) == 0;
    return BadInput(fmt::format("{}: byte 0: {}", name_, other_version ? "only ROS bag format 2.0 is read" : "not a ROS 1 bag"));
  }
  auto at = [&](std::size_t off) { return where(off); };
  std::uint64_t index_pos = 0;
  auto st = for_each_record(bytes_, kMagicSize, at, [&](const Record& r) -> Result<bool> {
    if (r.op() != kBagHeader) return BadInput(fmt::format("{}: the first record is not the bag header", at(r.offset)));
    auto pos = field_as<std::uint64_t>(r, "index_pos", at(r.offset));
    if (!pos) return pos.error();
    index_pos = *pos;
    return false;
  });
  if (!st) return st;
  if (index_pos == 0)
    return BadInput(fmt::format("{}: the bag header's index_pos is 0: the bag was not closed (run `rosbag reindex`)", name_));
  if (index_pos > bytes_.size())
    return BadInput(fmt::format("{}: index at byte {} lies past the end ({} bytes): the file is truncated", name_, index_pos, bytes_.size()));
  index_pos_ = static_cast<std::size_t>(index_pos);
  std::map<std::uint32_t, std::uint64_t> stated;
  st = for_each_record(bytes_, index_pos_, at, [&](const Record& r) -> Result<bool> {
    if (r.op() == kConnection) {
      if (auto s = add_connection(r, at(r.offset)); !s) return s.error();
    } else if (r.op() == kChunkInfo) {
      WireReader in(r.data, Wire::kRos1);
      while (in.ok() && in.remaining() > 0) {
        const std::uint32_t conn = in.u32();
        stated[conn] += in.u32();
      }
      if (!in.ok()) return BadInput(fmt::format("{}: chunk info: {}", at(r.offset), in.error()));
    }
    return true;
  });
  if (!st) return st;
  std::vector<std::uint64_t> counts;
  if (auto s = count_messages(counts); !s) return s;
  std::vector<std::uint64_t> expected(topics_.size(), 0);
  for (const auto& [conn, n] : stated) {
    const auto topic = connection_topic_.find(conn);
    if (topic == connection_topic_.end())
      return BadInput(fmt::format("{}: chunk info counts messages of connection {}, which has no connection record", name_, conn));
    expected[topic->second] += n;
  }
  for (std::size_t i = 0; i < topics_.size(); ++i) {
    topics_[i].count = counts[i];
    if (expected[i] != counts[i])
      return BadInput(fmt::format("{}: topic {}: the chunk info records state {} messages, the chunks hold {}", name_,
                                  topics_[i].name, expected[i], counts[i]));
  }
  return {};
}

}  // namespace

Result<std::unique_ptr<Bag>> open_ros1_bytes(std::vector<std::uint8_t> bytes, const std::string& name) {
  return open_buffered_bytes<Ros1Bag>(std::move(bytes), name);
}

Result<std::unique_ptr<Bag>> open_ros1_bag(const std::filesystem::path& bag) { return open_buffered_file<Ros1Bag>(bag); }

}  // namespace texgrid::formats::rosbag
