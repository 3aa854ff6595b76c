#pragma once
// Minimal MCAP and ROS 1 bag writers for the tests (texgrid itself writes rosbag2 sqlite3 only):
// they lay out the records as the specifications do, so the readers meet every chunk compression
// (MCAP: none, zstd, lz4; ROS 1: none, bz2, lz4) and the index records that state the counts.
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "formats/rosbag/decompress.hpp"

namespace texgrid::testing {

using Bytes = std::vector<std::uint8_t>;

struct TestMessage {
  std::string topic;  ///< one of the writer's topics
  std::int64_t t_ns = 0;
  Bytes data;
};
struct TestTopic {
  std::string name, type;
};

inline void put(Bytes& b, const void* p, std::size_t n) {
  const std::size_t at = b.size();
  b.resize(at + n);
  if (n > 0) std::memcpy(b.data() + at, p, n);
}
template <class T>
void put(Bytes& b, T v) {
  put(b, &v, sizeof(T));
}
inline void put_string(Bytes& b, const std::string& s) {
  put(b, static_cast<std::uint32_t>(s.size()));
  put(b, s.data(), s.size());
}

// ---- MCAP (mcap.dev/spec) ----
inline void mcap_record(Bytes& out, std::uint8_t op, const Bytes& body) {
  put(out, op);
  put(out, static_cast<std::uint64_t>(body.size()));
  put(out, body.data(), body.size());
}

/// One chunk per `per_chunk` messages with `compression` ("", "zstd", "lz4"); schemas and channels in
/// the first chunk and in the summary with a Statistics record.
inline Bytes write_mcap(const std::vector<TestTopic>& topics, const std::vector<TestMessage>& messages,
                        const std::string& compression, std::size_t per_chunk = 4) {
  Bytes out = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  Bytes header;
  put_string(header, "ros2");
  put_string(header, "texgrid tests");
  mcap_record(out, 0x01, header);
  std::map<std::string, std::uint16_t> channel;
  Bytes defs;  // schema + channel records
  for (std::size_t i = 0; i < topics.size(); ++i) {
    const auto id = static_cast<std::uint16_t>(i + 1);
    channel[topics[i].name] = id;
    Bytes schema, ch;
    put(schema, id);
    put_string(schema, topics[i].type);
    put_string(schema, "ros2msg");
    put_string(schema, "");
    mcap_record(defs, 0x03, schema);
    put(ch, id);
    put(ch, id);
    put_string(ch, topics[i].name);
    put_string(ch, "cdr");
    put(ch, std::uint32_t{0});  // metadata map, empty
    mcap_record(defs, 0x04, ch);
  }
  std::map<std::uint16_t, std::uint64_t> counts;
  for (std::size_t start = 0; start < messages.size(); start += per_chunk) {
    Bytes records = start == 0 ? defs : Bytes{};
    std::uint64_t t_lo = UINT64_MAX, t_hi = 0;
    for (std::size_t k = start; k < std::min(messages.size(), start + per_chunk); ++k) {
      const auto& m = messages[k];
      Bytes body;
      put(body, channel.at(m.topic));
      put(body, static_cast<std::uint32_t>(k));
      put(body, static_cast<std::uint64_t>(m.t_ns));
      put(body, static_cast<std::uint64_t>(m.t_ns));
      put(body, m.data.data(), m.data.size());
      mcap_record(records, 0x05, body);
      ++counts[channel.at(m.topic)];
      t_lo = std::min<std::uint64_t>(t_lo, m.t_ns), t_hi = std::max<std::uint64_t>(t_hi, m.t_ns);
    }
    const Bytes packed = *formats::rosbag::compress(records, compression);
    Bytes chunk;
    put(chunk, t_lo);
    put(chunk, t_hi);
    put(chunk, static_cast<std::uint64_t>(records.size()));
    put(chunk, static_cast<std::uint32_t>(crc32(0L, records.data(), static_cast<uInt>(records.size()))));
    put_string(chunk, compression);
    put(chunk, static_cast<std::uint64_t>(packed.size()));
    put(chunk, packed.data(), packed.size());
    mcap_record(out, 0x06, chunk);
  }
  mcap_record(out, 0x0F, Bytes(4, 0));  // data end, no CRC
  const std::uint64_t summary_start = out.size();
  out.insert(out.end(), defs.begin(), defs.end());
  Bytes stats;
  put(stats, static_cast<std::uint64_t>(messages.size()));
  put(stats, static_cast<std::uint16_t>(topics.size()));
  put(stats, static_cast<std::uint32_t>(topics.size()));
  put(stats, std::uint32_t{0}), put(stats, std::uint32_t{0}), put(stats, std::uint32_t{0});
  put(stats, std::uint64_t{0}), put(stats, std::uint64_t{0});
  put(stats, static_cast<std::uint32_t>(counts.size() * 10));
  for (const auto& [id, n] : counts) put(stats, id), put(stats, n);
  mcap_record(out, 0x0B, stats);
  Bytes footer;
  put(footer, summary_start);
  put(footer, std::uint64_t{0});
  put(footer, std::uint32_t{0});
  mcap_record(out, 0x02, footer);
  const std::uint8_t magic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  put(out, magic, 8);
  return out;
}

// ---- ROS 1 bag format 2.0 (wiki.ros.org/Bags/Format/2.0) ----
using Fields = std::vector<std::pair<std::string, Bytes>>;
template <class T>
Bytes field_bytes(T v) {
  Bytes b;
  put(b, v);
  return b;
}
inline Bytes text_bytes(const std::string& s) { return Bytes(s.begin(), s.end()); }

inline void ros1_record(Bytes& out, const Fields& fields, const Bytes& data) {
  Bytes header;
  for (const auto& [name, value] : fields) {
    put(header, static_cast<std::uint32_t>(name.size() + 1 + value.size()));
    put(header, name.data(), name.size());
    header.push_back('=');
    put(header, value.data(), value.size());
  }
  put(out, static_cast<std::uint32_t>(header.size()));
  put(out, header.data(), header.size());
  put(out, static_cast<std::uint32_t>(data.size()));
  put(out, data.data(), data.size());
}

inline std::uint64_t ros1_time(std::int64_t ns) {
  return static_cast<std::uint64_t>(ns / 1000000000) | (static_cast<std::uint64_t>(ns % 1000000000) << 32);
}

/// One chunk per `per_chunk` messages with `compression` ("none", "bz2", "lz4"), index data after each
/// chunk, then connections and chunk infos at index_pos.
inline Bytes write_ros1_bag(const std::vector<TestTopic>& topics, const std::vector<TestMessage>& messages,
                            const std::string& compression, std::size_t per_chunk = 4) {
  const std::string magic = "#ROSBAG V2.0\n";
  Bytes out(magic.begin(), magic.end());
  const std::size_t header_at = out.size();
  auto bag_header = [&](std::uint64_t index_pos, std::uint32_t chunks) {
    Bytes rec;
    ros1_record(rec, {{"op", {0x03}}, {"index_pos", field_bytes(index_pos)},
                      {"conn_count", field_bytes(static_cast<std::uint32_t>(topics.size()))}, {"chunk_count", field_bytes(chunks)}},
                Bytes(4096 - 4 - 4 - 69, ' '));
    return rec;
  };
  const Bytes placeholder = bag_header(0, 0);
  out.insert(out.end(), placeholder.begin(), placeholder.end());
  std::map<std::string, std::uint32_t> conn;
  Bytes connections;
  for (std::size_t i = 0; i < topics.size(); ++i) {
    conn[topics[i].name] = static_cast<std::uint32_t>(i);
    Bytes header;
    for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
             {"topic", topics[i].name}, {"type", topics[i].type}, {"md5sum", "*"}, {"message_definition", ""}}) {
      put(header, static_cast<std::uint32_t>(k.size() + 1 + v.size()));
      put(header, k.data(), k.size());
      header.push_back('=');
      put(header, v.data(), v.size());
    }
    ros1_record(connections, {{"op", {0x07}}, {"conn", field_bytes(static_cast<std::uint32_t>(i))}, {"topic", text_bytes(topics[i].name)}},
                header);
  }
  Bytes chunk_infos;
  std::uint32_t chunks = 0;
  for (std::size_t start = 0; start < messages.size(); start += per_chunk, ++chunks) {
    Bytes records = start == 0 ? connections : Bytes{};
    std::map<std::uint32_t, std::vector<std::pair<std::uint64_t, std::uint32_t>>> index;
    std::int64_t t_lo = INT64_MAX, t_hi = 0;
    for (std::size_t k = start; k < std::min(messages.size(), start + per_chunk); ++k) {
      const auto& m = messages[k];
      index[conn.at(m.topic)].push_back({ros1_time(m.t_ns), static_cast<std::uint32_t>(records.size())});
      ros1_record(records, {{"op", {0x02}}, {"conn", field_bytes(conn.at(m.topic))}, {"time", field_bytes(ros1_time(m.t_ns))}}, m.data);
      t_lo = std::min(t_lo, m.t_ns), t_hi = std::max(t_hi, m.t_ns);
    }
    const std::uint64_t chunk_pos = out.size();
    ros1_record(out, {{"op", {0x05}}, {"compression", text_bytes(compression)}, {"size", field_bytes(static_cast<std::uint32_t>(records.size()))}},
                *formats::rosbag::compress(records, compression == "none" ? "" : compression));
    Bytes info_data;
    for (const auto& [c, entries] : index) {
      Bytes idx;
      for (const auto& [t, off] : entries) put(idx, t), put(idx, off);
      ros1_record(out, {{"op", {0x04}}, {"ver", field_bytes(std::uint32_t{1})}, {"conn", field_bytes(c)},
                        {"count", field_bytes(static_cast<std::uint32_t>(entries.size()))}}, idx);
      put(info_data, c), put(info_data, static_cast<std::uint32_t>(entries.size()));
    }
    ros1_record(chunk_infos, {{"op", {0x06}}, {"ver", field_bytes(std::uint32_t{1})}, {"chunk_pos", field_bytes(chunk_pos)},
                              {"start_time", field_bytes(ros1_time(t_lo))}, {"end_time", field_bytes(ros1_time(t_hi))},
                              {"count", field_bytes(static_cast<std::uint32_t>(index.size()))}}, info_data);
  }
  const std::uint64_t index_pos = out.size();
  out.insert(out.end(), connections.begin(), connections.end());
  out.insert(out.end(), chunk_infos.begin(), chunk_infos.end());
  const Bytes final_header = bag_header(index_pos, chunks);
  std::memcpy(out.data() + header_at, final_header.data(), final_header.size());
  return out;
}

}  // namespace texgrid::testing
