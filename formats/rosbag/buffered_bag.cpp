#include "formats/rosbag/buffered_bag.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <limits>

#include "formats/input_file.hpp"

namespace texgrid::formats::rosbag {

const BagTopic* Bag::find_topic(const std::string& name) const {
  for (const auto& t : topics())
    if (t.name == name) return &t;
  return nullptr;
}

Result<std::vector<std::uint8_t>> read_file_bytes(const std::filesystem::path& path) {
  auto in = open_input_file(path);
  if (!in) return in.error();
  in->seekg(0, std::ios::end);
  const std::streamoff size = in->tellg();
  in->seekg(0);
  if (size < 0) return BadInput(fmt::format("{}: cannot read", path.string()));
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  if (!in->read(reinterpret_cast<char*>(bytes.data()), size)) return BadInput(fmt::format("{}: cannot read", path.string()));
  return bytes;
}

std::string BufferedBag::where(std::size_t offset) const { return fmt::format("{}: byte {}", name_, offset); }

Status BufferedBag::count_messages(std::vector<std::uint64_t>& counts) {
  counts.assign(topics_.size(), 0);
  std::int64_t lo = std::numeric_limits<std::int64_t>::max(), hi = std::numeric_limits<std::int64_t>::min();
  auto st = walk([&](const WalkedMessage& m) {
    ++counts[m.topic];
    lo = std::min(lo, m.log_time_ns), hi = std::max(hi, m.log_time_ns);
    return Status{};
  });
  if (!st) return st;
  if (lo <= hi) start_ns = lo, end_ns = hi;
  return {};
}

Status BufferedBag::read(const std::set<std::string>& topics, const MessageVisitor& visit) const {
  struct Kept {
    std::size_t topic;
    std::int64_t t;
    std::vector<std::uint8_t> data;
    std::string place;
  };
  std::vector<bool> wanted(topics_.size());
  for (std::size_t i = 0; i < topics_.size(); ++i) wanted[i] = topics.empty() || topics.count(topics_[i].name) > 0;
  std::vector<Kept> kept;
  auto st = walk([&](const WalkedMessage& m) {
    if (wanted[m.topic]) kept.push_back({m.topic, m.log_time_ns, {m.data.begin(), m.data.end()}, m.place});
    return Status{};
  });
  if (!st) return st;
  std::stable_sort(kept.begin(), kept.end(), [](const Kept& a, const Kept& b) { return a.t < b.t; });
  for (const auto& k : kept) {
    if (auto s = visit({&topics_[k.topic], k.t, k.data, k.place}); !s) return s;
  }
  return {};
}

}  // namespace texgrid::formats::rosbag
