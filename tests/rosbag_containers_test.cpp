// The three bag containers on generated bags: every chunk compression, messages in receive-time
// order, counts from the index, and damaged or truncated files as errors that name the place.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "formats/rosbag/bag.hpp"
#include "formats/rosbag/decompress.hpp"
#include "formats/rosbag/messages.hpp"
#include "formats/rosbag/rosbag2_writer.hpp"
#include "testing/poses_fixtures.hpp"
#include "testing/rosbag_test_writers.hpp"

namespace texgrid::formats::rosbag {
namespace {

using ::testing::HasSubstr;
using testing::Bytes;

std::vector<testing::TestTopic> topics(bool ros1) {
  return {{"/scan", ros1 ? "sensor_msgs/LaserScan" : "sensor_msgs/msg/LaserScan"},
          {"/odom", ros1 ? "nav_msgs/Odometry" : "nav_msgs/msg/Odometry"}};
}

/// 10 scans and 13 odometry messages; recorded slightly out of order (a late odometry message).
std::vector<testing::TestMessage> messages(Wire w) {
  std::vector<testing::TestMessage> out;
  for (int i = 0; i < 10; ++i) {
    LaserScanMsg s;
    s.header = {1000000000LL * (100 + i), "laser"};
    s.ranges = {float(i), 1.0f};
    out.push_back({"/scan", s.header.stamp_ns, encode_laser_scan(s, w)});
  }
  for (int i = 0; i < 13; ++i) {
    OdometryMsg o;
    o.header = {1000000000LL * 100 + 777000000LL * i, "odom"};
    o.pose.position.x = i;
    out.push_back({"/odom", o.header.stamp_ns, encode_odometry(o, w)});
  }
  std::swap(out[3], out[15]);
  return out;
}

void expect_reads_back(const Bag& bag, Wire w) {
  ASSERT_EQ(bag.topics().size(), 2u);
  ASSERT_NE(bag.find_topic("/scan"), nullptr);
  EXPECT_EQ(bag.find_topic("/scan")->count, 10u);
  EXPECT_EQ(bag.find_topic("/odom")->count, 13u);
  EXPECT_EQ(bag.find_topic("/scan")->wire, w);
  EXPECT_EQ(bag.start_ns, 100000000000LL);
  EXPECT_EQ(bag.end_ns, 109324000000LL);  // the last odometry message
  std::int64_t last = 0;
  int scans = 0;
  auto st = bag.read({"/scan"}, [&](const BagMessage& m) -> Status {
    EXPECT_GE(m.log_time_ns, last);
    last = m.log_time_ns;
    auto s = decode_laser_scan(m.data, m.topic->wire);
    if (!s) return s.error();
    EXPECT_FLOAT_EQ(s->ranges[0], float(scans));  // in time order
    ++scans;
    return {};
  });
  ASSERT_TRUE(st) << st.error().message;
  EXPECT_EQ(scans, 10);
  std::size_t all = 0;
  last = 0;
  ASSERT_TRUE(bag.read({}, [&](const BagMessage& m) {
    EXPECT_GE(m.log_time_ns, last);
    last = m.log_time_ns;
    ++all;
    return Status{};
  }));
  EXPECT_EQ(all, 23u);
}

class Mcap : public ::testing::TestWithParam<std::string> {};

TEST_P(Mcap, ReadsEveryChunkCompressionInTimeOrder) {
  auto bag = open_mcap_bytes(testing::write_mcap(topics(false), messages(Wire::kCdr), GetParam()), "t.mcap");
  ASSERT_TRUE(bag) << bag.error().message;
  expect_reads_back(**bag, Wire::kCdr);
}

TEST_P(Mcap, TruncatedOrDamagedIsAnErrorNamingThePlace) {
  const Bytes good = testing::write_mcap(topics(false), messages(Wire::kCdr), GetParam());
  for (std::size_t n : {std::size_t{0}, std::size_t{7}, good.size() / 2, good.size() - 1}) {
    auto bag = open_mcap_bytes(Bytes(good.begin(), good.begin() + std::ptrdiff_t(n)), "t.mcap");
    ASSERT_FALSE(bag) << n;
    EXPECT_THAT(bag.error().message, HasSubstr("t.mcap: byte"));
  }
  // A byte flipped inside the first chunk's records (past its 8-byte magic and header record).
  Bytes damaged = good;
  const std::size_t chunk_body = 8 + 9 + 4 + 4 + 4 + 13 + 9;  // magic, header record, chunk opcode+length
  damaged[chunk_body + 8 + 8 + 8 + 4 + 4 + GetParam().size() + 8 + 40] ^= 0x5a;
  auto bag = open_mcap_bytes(damaged, "t.mcap");
  ASSERT_FALSE(bag);
  EXPECT_THAT(bag.error().message, HasSubstr("(chunk 0)"));
}

INSTANTIATE_TEST_SUITE_P(Compressions, Mcap, ::testing::Values("", "zstd", "lz4"));

TEST(McapCounts, StatisticsDisagreeingWithTheDataIsAnError) {
  auto msgs = messages(Wire::kCdr);
  Bytes stated = testing::write_mcap(topics(false), msgs, "");
  msgs.pop_back();  // one odometry message fewer in the data, the statistics of the full set
  Bytes fewer = testing::write_mcap(topics(false), msgs, "");
  // Same layout up to the last chunk: splice the full set's statistics count into the shorter file.
  const auto find_stats = [](const Bytes& b) {
    for (std::size_t i = b.size() - 8 - 29; i-- > 0;)
      if (b[i] == 0x0B && b[i + 1] == 66) return i;
    return std::size_t{0};
  };
  const std::size_t s_full = find_stats(stated), s_fewer = find_stats(fewer);
  ASSERT_GT(s_full, 0u);
  ASSERT_GT(s_fewer, 0u);
  std::copy(stated.begin() + std::ptrdiff_t(s_full), stated.begin() + std::ptrdiff_t(s_full + 9 + 66),
            fewer.begin() + std::ptrdiff_t(s_fewer));
  auto bag = open_mcap_bytes(fewer, "t.mcap");
  ASSERT_FALSE(bag);
  EXPECT_THAT(bag.error().message, HasSubstr("topic /odom: the statistics record states 13 messages, the data section holds 12"));
}

class Ros1 : public ::testing::TestWithParam<std::string> {};

TEST_P(Ros1, ReadsEveryChunkCompressionInTimeOrder) {
  auto bag = open_ros1_bytes(testing::write_ros1_bag(topics(true), messages(Wire::kRos1), GetParam()), "t.bag");
  ASSERT_TRUE(bag) << bag.error().message;
  expect_reads_back(**bag, Wire::kRos1);
}

TEST_P(Ros1, TruncatedOrDamagedIsAnErrorNamingThePlace) {
  const Bytes good = testing::write_ros1_bag(topics(true), messages(Wire::kRos1), GetParam());
  for (std::size_t n : {std::size_t{0}, std::size_t{12}, std::size_t{5000}, good.size() - 1}) {
    auto bag = open_ros1_bytes(Bytes(good.begin(), good.begin() + std::ptrdiff_t(n)), "t.bag");
    ASSERT_FALSE(bag) << n;
    EXPECT_THAT(bag.error().message, HasSubstr("t.bag"));
  }
  // Not closed: index_pos still 0.
  Bytes open = good;
  const std::string key = "index_pos=";
  const auto at = std::search(open.begin(), open.end(), key.begin(), key.end()) + std::ptrdiff_t(key.size());
  std::fill(at, at + 8, 0);
  EXPECT_THAT(open_ros1_bytes(open, "t.bag").error().message, HasSubstr("rosbag reindex"));
  if (GetParam() == "none") return;
  // A byte flipped in the compressed data of the first chunk.
  Bytes damaged = good;
  const std::string chunk_key = "compression=" + GetParam();
  const auto chunk = std::search(damaged.begin(), damaged.end(), chunk_key.begin(), chunk_key.end());
  ASSERT_NE(chunk, damaged.end());
  *(chunk + 60) ^= 0x5a;
  auto bag = open_ros1_bytes(damaged, "t.bag");
  ASSERT_FALSE(bag);
  EXPECT_THAT(bag.error().message, HasSubstr("(chunk 0)"));
}

INSTANTIATE_TEST_SUITE_P(Compressions, Ros1, ::testing::Values("none", "bz2", "lz4"));

TEST(Ros1Counts, ChunkInfoDisagreeingWithTheChunksIsAnError) {
  Bytes b = testing::write_ros1_bag(topics(true), messages(Wire::kRos1), "none", 100);
  // The one chunk info record's data: (conn 0, count 10), (conn 1, count 13) at the very end.
  ASSERT_EQ(b[b.size() - 4], 13);
  b[b.size() - 4] = 14;
  auto bag = open_ros1_bytes(b, "t.bag");
  ASSERT_FALSE(bag);
  EXPECT_THAT(bag.error().message, HasSubstr("topic /odom: the chunk info records state 14 messages, the chunks hold 13"));
}

// The stated size bounds the output but is never trusted for the allocation: a chunk claiming a
// terabyte fails after decoding what it really holds.
TEST(Decompress, StatedSizesAreCheckedWithoutTrustingThem) {
  Bytes data(100000);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>((i * 7) % 13);
  for (const std::string codec : {"zstd", "lz4", "bz2"}) {
    const Bytes packed = *compress(data, codec);
    auto same = decompress(packed, codec, data.size());
    ASSERT_TRUE(same) << codec << ": " << same.error().message;
    EXPECT_EQ(*same, data);
    auto huge = decompress(packed, codec, std::uint64_t{1} << 40);
    ASSERT_FALSE(huge) << codec;
    EXPECT_THAT(huge.error().message, HasSubstr("100000 bytes decompressed, 1099511627776 stated"));
    auto fewer = decompress(packed, codec, data.size() - 1);
    ASSERT_FALSE(fewer) << codec;
    EXPECT_THAT(fewer.error().message, ::testing::AnyOf(HasSubstr("more data than the stated size"),
                                                         HasSubstr("100000 bytes decompressed, 99999 stated")));
    auto much_fewer = decompress(packed, codec, 1000);
    ASSERT_FALSE(much_fewer) << codec;
    EXPECT_THAT(much_fewer.error().message, HasSubstr("more data than the stated size"));
    auto cut = decompress(std::span(packed).first(packed.size() / 2), codec, data.size());
    ASSERT_FALSE(cut) << codec;
    EXPECT_THAT(cut.error().message, HasSubstr(codec + ":"));
  }
  EXPECT_THAT(decompress(data, "snappy", 1).error().message, HasSubstr("unknown compression 'snappy'"));
}

TEST(EveryPrefix, NeverCrashes) {
  for (const Bytes& whole : {testing::write_mcap(topics(false), messages(Wire::kCdr), "zstd"),
                             testing::write_ros1_bag(topics(true), messages(Wire::kRos1), "bz2")}) {
    for (std::size_t n = 0; n < whole.size(); n += 7) {
      Bytes cut(whole.begin(), whole.begin() + std::ptrdiff_t(n));
      auto a = open_mcap_bytes(cut, "x");
      auto b = open_ros1_bytes(cut, "x");
      EXPECT_FALSE(a && b);
    }
  }
}

TEST(Rosbag2Sqlite, WriterAndReaderAgreeAndTheMetadataIsChecked) {
  testing::TempDir dir;
  {
    auto w = Rosbag2Writer::create(dir / "run");
    ASSERT_TRUE(w) << w.error().message;
    auto scan = (*w)->add_topic("/scan", "sensor_msgs/msg/LaserScan");
    auto odom = (*w)->add_topic("/odom", "nav_msgs/msg/Odometry");
    ASSERT_TRUE(scan && odom);
    for (const auto& m : messages(Wire::kCdr)) ASSERT_TRUE((*w)->write(m.topic == "/scan" ? *scan : *odom, m.t_ns, m.data));
    EXPECT_FALSE(std::filesystem::exists(dir / "run"));  // nothing in place before close
    ASSERT_TRUE((*w)->close());
  }
  auto bag = open_bag(dir / "run");
  ASSERT_TRUE(bag) << bag.error().message;
  expect_reads_back(**bag, Wire::kCdr);
  auto db = open_bag(dir / "run" / "run_0.db3");  // the storage file alone
  ASSERT_TRUE(db) << db.error().message;
  EXPECT_EQ((*db)->find_topic("/odom")->count, 13u);

  // metadata.yaml stating other counts than the database holds
  std::string meta = testing::read_text(dir / "run" / "metadata.yaml");
  const auto at = meta.find("message_count: 13");
  ASSERT_NE(at, std::string::npos);
  meta.replace(at, 17, "message_count: 12");
  testing::write_text(dir / "run" / "metadata.yaml", meta);
  auto bad = open_bag(dir / "run");
  ASSERT_FALSE(bad);
  EXPECT_THAT(bad.error().message, HasSubstr("topic /odom: metadata states 12 messages, the storage files hold 13"));
  EXPECT_THAT(bad.error().message, HasSubstr("metadata.yaml (line"));
}

TEST(Rosbag2Sqlite, DamagedDatabasesAreErrors) {
  testing::TempDir dir;
  auto w = Rosbag2Writer::create(dir / "run");
  ASSERT_TRUE(w);
  auto scan = (*w)->add_topic("/scan", "sensor_msgs/msg/LaserScan");
  for (const auto& m : messages(Wire::kCdr)) {
    if (m.topic == "/scan") {
      ASSERT_TRUE((*w)->write(*scan, m.t_ns, m.data));
    }
  }
  ASSERT_TRUE((*w)->close());
  const auto db = dir / "run" / "run_0.db3";
  const std::string bytes = testing::read_text(db);
  testing::write_text(dir / "half.db3", bytes.substr(0, bytes.size() / 2));
  testing::write_text(dir / "garbage.db3", "SQLite format 3" + std::string(200, 'x'));
  for (const char* name : {"half.db3", "garbage.db3"}) {
    Status st;
    auto bag = open_bag(dir / name);
    if (bag) st = (*bag)->read({}, [](const BagMessage&) { return Status{}; });
    else st = bag.error();
    ASSERT_FALSE(st) << name;
    EXPECT_THAT(st.error().message, HasSubstr(name));
  }
  testing::write_text(dir / "x.bag", "neither");
  EXPECT_THAT(open_bag(dir / "x.bag").error().message, HasSubstr("byte 0: neither"));
  EXPECT_THAT(open_bag(dir / "missing").error().message, HasSubstr("no such file"));
  // The writer refuses to replace a folder that is not a bag.
  testing::write_text(dir / "notes" / "a.txt", "keep me");
  EXPECT_FALSE(Rosbag2Writer::create(dir / "notes"));
  EXPECT_TRUE(std::filesystem::exists(dir / "notes" / "a.txt"));
}

}  // namespace
}  // namespace texgrid::formats::rosbag
