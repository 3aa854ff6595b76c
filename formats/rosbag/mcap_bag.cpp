// MCAP (mcap.dev/spec, version 0): magic, then records `opcode u8, length u64, content`; strings and
// byte arrays are u32-length-prefixed, maps u32-byte-length-prefixed, all little endian. Messages sit
// at top level or inside Chunk records (compression "", "zstd" or "lz4"; CRC-32 of the uncompressed
// records when non-zero). The summary section's Statistics record states the message counts per
// channel; the walk over the data section must agree with it.
#include <fmt/format.h>
#include <zlib.h>

#include <map>

#include "formats/rosbag/bag.hpp"
#include "formats/rosbag/buffered_bag.hpp"
#include "formats/rosbag/decompress.hpp"

namespace texgrid::formats::rosbag {
namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kStatistics = 0x0B, kDataEnd = 0x0F
};

struct Record {
  std::uint8_t op = 0;
  std::size_t offset = 0;  ///< of the opcode, within the buffer walked
  std::span<const std::uint8_t> body;
};

/// Splits `data` into records; `visit` returns false to stop early. Errors name `where(offset)`.
template <class Where, class Visit>
Status for_each_record(std::span<const std::uint8_t> data, const Where& where, const Visit& visit) {
  std::size_t pos = 0;
  while (pos < data.size()) {
    WireReader in(data.subspan(pos), Wire::kRos1);
    Record r;
    r.op = in.u8();
    const std::uint64_t length = in.u64();
    if (!in.ok()) return BadInput(fmt::format("{}: record header truncated ({} bytes left)", where(pos), data.size() - pos));
    if (length > in.remaining())
      return BadInput(fmt::format("{}: record (opcode 0x{:02x}) of {} bytes runs past the end ({} left): truncated",
                                  where(pos), r.op, length, in.remaining()));
    r.offset = pos;
    r.body = data.subspan(pos + 9, length);
    pos += 9 + length;
    Result<bool> go = visit(r);
    if (!go) return go.error();
    if (!*go) break;
  }
  return {};
}

class McapBag : public BufferedBag {
 public:
  using BufferedBag::BufferedBag;
  Status open();

 protected:
  Status walk(const std::function<Status(const WalkedMessage&)>& visit) const override;

 private:
  Status add_channel(const Record& r, const std::string& place);
  std::span<const std::uint8_t> data_section() const { return {bytes_.data() + 8, data_end_ - 8}; }
  std::map<std::uint16_t, std::size_t> channel_topic_;   ///< channel id -> topics_ index
  std::map<std::uint16_t, std::string> schema_name_;
  std::size_t data_end_ = 0;  ///< end of the data section (start of the summary or the footer)
  std::map<std::uint16_t, std::uint64_t> stated_counts_;
  bool has_statistics_ = false;
};

Status McapBag::add_channel(const Record& r, const std::string& place) {
  WireReader in(r.body, Wire::kRos1);
  if (r.op == kSchema) {
    const std::uint16_t id = in.u16();
    std::string name = in.string();
    if (!in.ok()) return BadInput(fmt::format("{}: schema record: {}", place, in.error()));
    schema_name_[id] = std::move(name);
    return {};
  }
  const std::uint16_t id = in.u16(), schema_id = in.u16();
  std::string topic = in.string(), encoding = in.string();
  if (!in.ok()) return BadInput(fmt::format("{}: channel record: {}", place, in.error()));
  if (channel_topic_.count(id)) return {};  // repeated in chunks and the summary
  BagTopic t;
  t.name = std::move(topic);
  t.encoding = encoding;
  t.wire = encoding == "ros1" ? Wire::kRos1 : Wire::kCdr;
  const auto schema = schema_name_.find(schema_id);
  t.type = schema != schema_name_.end() ? schema->second : std::string();
  channel_topic_[id] = topics_.size();
  topics_.push_back(std::move(t));
  return {};
}

Status McapBag::walk(const std::function<Status(const WalkedMessage&)>& visit) const {
  std::size_t chunk_no = 0;
  auto at_top = [&](std::size_t off) { return where(8 + off); };
  return for_each_record(data_section(), at_top, [&](const Record& r) -> Result<bool> {
    if (r.op == kDataEnd) return false;
    auto on_message = [&](const Record& m, const std::string& place) -> Status {
      WireReader in(m.body, Wire::kRos1);
      const std::uint16_t channel = in.u16();
      in.u32();  // sequence
      const std::uint64_t log_time = in.u64();
      in.u64();  // publish time
      if (!in.ok()) return BadInput(fmt::format("{}: message record: {}", place, in.error()));
      const auto topic = channel_topic_.find(channel);
      if (topic == channel_topic_.end()) return BadInput(fmt::format("{}: message on unknown channel {}", place, channel));
      return visit({topic->second, static_cast<std::int64_t>(log_time), m.body.subspan(22), place});
    };
    if (r.op == kMessage) {
      if (auto st = on_message(r, at_top(r.offset)); !st) return st.error();
      return true;
    }
    if (r.op != kChunk) return true;
    const std::string chunk_place = fmt::format("{} (chunk {})", at_top(r.offset), chunk_no++);
    WireReader in(r.body, Wire::kRos1);
    in.u64(), in.u64();  // message start and end time
    const std::uint64_t size = in.u64();
    const std::uint32_t crc = in.u32();
    const std::string compression = in.string();
    const std::uint64_t length = in.u64();
    if (!in.ok()) return BadInput(fmt::format("{}: chunk header: {}", chunk_place, in.error()));
    if (length > in.remaining())
      return BadInput(fmt::format("{}: chunk records of {} bytes exceed the record ({} left)", chunk_place, length, in.remaining()));
    auto records = decompress(in.raw(length), compression, size);
    if (!records) return BadInput(fmt::format("{}: {}", chunk_place, records.error().message));
    if (crc != 0 && crc32(0L, records->data(), static_cast<uInt>(records->size())) != crc)
      return BadInput(fmt::format("{}: CRC-32 of the uncompressed records does not match: damaged", chunk_place));
    std::size_t message_no = 0;
    auto in_chunk = [&](std::size_t off) { return fmt::format("{}, byte {} inside", chunk_place, off); };
    auto st = for_each_record(*records, in_chunk, [&](const Record& c) -> Result<bool> {
      if (c.op != kMessage) return true;  // schemas and channels were gathered by open()
      if (auto s = on_message(c, fmt::format("{} (message {})", in_chunk(c.offset), message_no++)); !s) return s.error();
      return true;
    });
    if (!st) return st.error();
    return true;
  });
}

Status McapBag::open() {
  if (bytes_.size() < 8 || !std::equal(kMagic, kMagic + 8, bytes_.begin()))
    return BadInput(fmt::format("{}: byte 0: not an MCAP file (no magic)", name_));
  // The footer (opcode, length 20, summary_start, summary_offset_start, summary_crc) before the closing magic.
  constexpr std::size_t kFooterSize = 1 + 8 + 20;
  const bool closed = bytes_.size() >= 16 + kFooterSize && std::equal(kMagic, kMagic + 8, bytes_.end() - 8) &&
                      bytes_[bytes_.size() - 8 - kFooterSize] == kFooter;
  if (!closed)
    return BadInput(fmt::format("{}: byte {}: no footer and closing magic: the file is truncated (an MCAP ends with them)",
                                name_, bytes_.size()));
  WireReader footer(std::span<const std::uint8_t>(bytes_).subspan(bytes_.size() - 8 - kFooterSize + 9, 20), Wire::kRos1);
  const std::uint64_t summary_start = footer.u64();
  data_end_ = bytes_.size() - 8 - kFooterSize;
  if (summary_start != 0) {
    if (summary_start < 8 || summary_start > data_end_)
      return BadInput(fmt::format("{}: footer: summary start {} lies outside the file", name_, summary_start));
    data_end_ = summary_start;
    const auto summary = std::span<const std::uint8_t>(bytes_).subspan(summary_start, bytes_.size() - 8 - kFooterSize - summary_start);
    auto at = [&](std::size_t off) { return where(summary_start + off); };
    auto st = for_each_record(summary, at, [&](const Record& r) -> Result<bool> {
      if (r.op == kSchema || r.op == kChannel) {
        if (auto s = add_channel(r, at(r.offset)); !s) return s.error();
      } else if (r.op == kStatistics) {
        WireReader in(r.body, Wire::kRos1);
        in.u64(), in.u16(), in.u32(), in.u32(), in.u32(), in.u32(), in.u64(), in.u64();
        const std::uint32_t map_bytes = in.u32();
        for (std::size_t end = in.offset() + map_bytes; in.ok() && in.offset() < end;) {
          const std::uint16_t channel = in.u16();
          stated_counts_[channel] = in.u64();
        }
        if (!in.ok()) return BadInput(fmt::format("{}: statistics record: {}", at(r.offset), in.error()));
        has_statistics_ = true;
      }
      return true;
    });
    if (!st) return st;
  }
  // Channels may also (or only) be in the data section, top level or inside chunks.
  const bool summary_had_channels = !channel_topic_.empty();
  if (!summary_had_channels) {
    auto at_top = [&](std::size_t off) { return where(8 + off); };
    auto st = for_each_record(data_section(), at_top, [&](const Record& r) -> Result<bool> {
      if (r.op == kDataEnd) return false;
      if (r.op == kSchema || r.op == kChannel) {
        if (auto s = add_channel(r, at_top(r.offset)); !s) return s.error();
      } else if (r.op == kChunk) {
        WireReader in(r.body, Wire::kRos1);
        in.u64(), in.u64();
        const std::uint64_t size = in.u64();
        in.u32();
        const std::string compression = in.string();
        const std::uint64_t length = in.u64();
        if (!in.ok() || length > in.remaining()) return BadInput(fmt::format("{}: chunk header damaged", at_top(r.offset)));
        auto records = decompress(in.raw(length), compression, size);
        if (!records) return BadInput(fmt::format("{} (chunk): {}", at_top(r.offset), records.error().message));
        auto inside = [&](std::size_t off) { return fmt::format("{} (chunk), byte {} inside", at_top(r.offset), off); };
        auto s = for_each_record(*records, inside, [&](const Record& c) -> Result<bool> {
          if (c.op == kSchema || c.op == kChannel)
            if (auto s2 = add_channel(c, inside(c.offset)); !s2) return s2.error();
          return true;
        });
        if (!s) return s.error();
      }
      return true;
    });
    if (!st) return st;
  }
  std::vector<std::uint64_t> counts;
  if (auto st = count_messages(counts); !st) return st;
  for (const auto& [channel, index] : channel_topic_) {
    topics_[index].count = counts[index];
    if (!has_statistics_) continue;
    const auto stated = stated_counts_.find(channel);
    const std::uint64_t expected = stated == stated_counts_.end() ? 0 : stated->second;
    if (expected != counts[index])
      return BadInput(fmt::format("{}: topic {}: the statistics record states {} messages, the data section holds {}",
                                  name_, topics_[index].name, expected, counts[index]));
  }
  return {};
}

}  // namespace

Result<std::unique_ptr<Bag>> open_mcap_bytes(std::vector<std::uint8_t> bytes, const std::string& name) {
  return open_buffered_bytes<McapBag>(std::move(bytes), name);
}

Result<std::unique_ptr<Bag>> open_mcap_bag(const std::filesystem::path& mcap) { return open_buffered_file<McapBag>(mcap); }

}  // namespace texgrid::formats::rosbag
