// A rosbag2 folder: metadata.yaml (rosbag2_bagfile_information: storage_identifier,
// relative_file_paths, topics_with_message_count) and its storage files, .db3 or .mcap. The counts
// metadata.yaml states must be what the files hold. Split bags (several files) read as one.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>

#include "formats/rosbag/bag.hpp"
#include "formats/yaml_fields.hpp"

namespace texgrid::formats::rosbag {
namespace fs = std::filesystem;
namespace {

/// The files of a split bag as one bag: topics merged by name, messages merged by receive time.
class SplitBag : public Bag {
 public:
  explicit SplitBag(std::vector<std::unique_ptr<Bag>> parts) : parts_(std::move(parts)) {
    bool any = false;
    for (const auto& part : parts_) {
      for (const auto& t : part->topics()) {
        auto it = std::find_if(topics_.begin(), topics_.end(), [&](const BagTopic& x) { return x.name == t.name; });
        if (it == topics_.end()) topics_.push_back(t);
        else it->count += t.count;
      }
      if (part->start_ns == 0 && part->end_ns == 0) continue;
      start_ns = any ? std::min(start_ns, part->start_ns) : part->start_ns;
      end_ns = any ? std::max(end_ns, part->end_ns) : part->end_ns;
      any = true;
    }
  }
  const std::vector<BagTopic>& topics() const override { return topics_; }
  std::vector<fs::path> files() const override {
    std::vector<fs::path> all;
    for (const auto& part : parts_)
      for (const auto& f : part->files()) all.push_back(f);
    return all;
  }
  Status read(const std::set<std::string>& topics, const MessageVisitor& visit) const override {
    if (parts_.size() == 1) {  // topics are the part's own: re-point them at ours
      return parts_[0]->read(topics, [&](const BagMessage& m) {
        BagMessage ours = m;
        ours.topic = find_topic(m.topic->name);
        return visit(ours);
      });
    }
    struct Kept {
      const BagTopic* topic;
      std::int64_t t;
      std::vector<std::uint8_t> data;
      std::string place;
    };
    std::vector<Kept> kept;
    for (const auto& part : parts_) {
      auto st = part->read(topics, [&](const BagMessage& m) {
        kept.push_back({find_topic(m.topic->name), m.log_time_ns, {m.data.begin(), m.data.end()}, m.place});
        return Status{};
      });
      if (!st) return st;
    }
    std::stable_sort(kept.begin(), kept.end(), [](const Kept& a, const Kept& b) { return a.t < b.t; });
    for (const auto& k : kept)
      if (auto st = visit({k.topic, k.t, k.data, k.place}); !st) return st;
    return {};
  }

 private:
  std::vector<std::unique_ptr<Bag>> parts_;
  std::vector<BagTopic> topics_;
};

Result<std::unique_ptr<Bag>> open_storage_file(const fs::path& file, const std::string& storage) {
  if (storage == "mcap" || file.extension() == ".mcap") return open_mcap_bag(file);
  return open_sqlite_bag(file);
}

}  // namespace

Result<std::unique_ptr<Bag>> open_rosbag2_folder(const fs::path& dir) {
  const fs::path meta_path = dir / "metadata.yaml";
  auto root = yaml::load_file(meta_path);
  if (!root) return root.error();
  const std::string where = meta_path.string();
  const YAML::Node info = (*root)["rosbag2_bagfile_information"];
  if (!info.IsMap()) return BadInput(fmt::format("{}: no 'rosbag2_bagfile_information' mapping: not a rosbag2 metadata file", where));
  std::string storage, compression;
  if (auto st = yaml::read_field(info, "storage_identifier", storage, where); !st) return st.error();
  if (auto st = yaml::read_field(info, "compression_format", compression, where, /*optional=*/true); !st) return st.error();
  if (!compression.empty())
    return BadInput(fmt::format("{}: compression_format '{}': compressed rosbag2 files are not read (decompress with `ros2 bag convert`)", where, compression));
  if (storage != "sqlite3" && storage != "mcap")
    return BadInput(fmt::format("{}: storage_identifier '{}': sqlite3 and mcap are read", where, storage));
  const YAML::Node paths = info["relative_file_paths"];
  if (!paths.IsSequence() || paths.size() == 0) return BadInput(fmt::format("{}: 'relative_file_paths' lists no file", where));
  std::vector<std::unique_ptr<Bag>> parts;
  for (const auto& p : paths) {
    if (!p.IsScalar()) return BadInput(fmt::format("{} ({}): relative_file_paths: expected a file name", where, yaml::line_of(p)));
    auto part = open_storage_file(dir / p.Scalar(), storage);
    if (!part) return part.error();
    parts.push_back(std::move(part).value());
  }
  auto bag = std::make_unique<SplitBag>(std::move(parts));
  // The counts metadata.yaml states, against what the files hold.
  const YAML::Node listed = info["topics_with_message_count"];
  if (listed.IsSequence()) {
    for (const auto& entry : listed) {
      std::string name;
      std::uint64_t count = 0;
      const YAML::Node topic = entry["topic_metadata"];
      Status st = yaml::read_field(topic, "name", name, where);
      if (st) st = yaml::read_field(entry, "message_count", count, where);
      if (!st) return st.error();
      const BagTopic* held = bag->find_topic(name);
      const std::uint64_t actual = held ? held->count : 0;
      if (actual != count)
        return BadInput(fmt::format("{} ({}): topic {}: metadata states {} messages, the storage files hold {}", where,
                                    yaml::line_of(entry), name, count, actual));
    }
  }
  return std::unique_ptr<Bag>(std::move(bag));
}

Result<std::unique_ptr<Bag>> open_bag(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    if (fs::is_regular_file(path / "metadata.yaml", ec)) return open_rosbag2_folder(path);
    return BadInput(fmt::format("{}: a folder without metadata.yaml is not a rosbag2 bag", path.string()));
  }
  if (!fs::exists(path, ec)) return BadInput(fmt::format("{}: no such file or folder", path.string()));
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  const auto starts_with = [&](const char* magic, std::size_t n) {
    return bytes->size() >= n && std::equal(magic, magic + n, reinterpret_cast<const char*>(bytes->data()));
  };
  if (starts_with("\x89MCAP", 5)) return open_mcap_bytes(std::move(bytes).value(), path.string());
  if (starts_with("#ROSBAG", 7)) return open_ros1_bytes(std::move(bytes).value(), path.string());
  if (starts_with("SQLite format 3", 15)) return open_sqlite_bag(path);
  return BadInput(fmt::format("{}: byte 0: neither a rosbag2 folder, an MCAP file, a sqlite3 .db3 nor a ROS 1 bag", path.string()));
}

}  // namespace texgrid::formats::rosbag
