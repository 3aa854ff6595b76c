// Tables as rosbag2_storage_default_plugins (schema version 3, Humble) creates them.
#include "formats/rosbag/rosbag2_writer.hpp"

#include <fmt/format.h>
#include <sqlite3.h>
#include <unistd.h>

#include <fstream>
#include <limits>
#include <map>

#include "formats/atomic_file.hpp"

namespace texgrid::formats::rosbag {
namespace fs = std::filesystem;

struct Rosbag2Writer::Impl {
  fs::path dir, temp_dir, db_path;
  sqlite3* db = nullptr;
  sqlite3_stmt* insert = nullptr;
  struct Topic {
    std::string name, type;
    std::uint64_t count = 0;
  };
  std::vector<Topic> topics;
  std::int64_t start_ns = std::numeric_limits<std::int64_t>::max(), end_ns = std::numeric_limits<std::int64_t>::min();
  std::uint64_t count = 0;
  bool closed = false;

  Error sql_error(const std::string& doing) const {
    return BadInput(fmt::format("{}: {}: {} (sqlite3)", db_path.string(), doing, db ? sqlite3_errmsg(db) : "no database"));
  }
  Status exec(const char* sql) {
    if (sqlite3_exec(db, sql, nullptr, nullptr, nullptr) != SQLITE_OK) return sql_error(sql);
    return {};
  }
  void release() {
    if (insert) sqlite3_finalize(insert), insert = nullptr;
    if (db) sqlite3_close(db), db = nullptr;
  }
  ~Impl() {
    release();
    if (!closed) {
      std::error_code ec;
      fs::remove_all(temp_dir, ec);
    }
  }
};

Rosbag2Writer::Rosbag2Writer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Rosbag2Writer::~Rosbag2Writer() = default;

namespace {
/// Only an earlier bag is replaced: a folder of metadata.yaml and .db3 / .mcap files.
Status check_replaceable(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return {};
  const auto refuse = [&](const std::string& why) {
    return BadInput(fmt::format("{}: {}; refusing to replace it with a bag", dir.string(), why));
  };
  if (!fs::is_directory(dir, ec)) return refuse("exists and is not a folder");
  if (!fs::is_regular_file(dir / "metadata.yaml", ec)) return refuse("is a folder without metadata.yaml (not a rosbag2 bag)");
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string ext = entry.path().extension().string();
    if (entry.path().filename() != "metadata.yaml" && ext != ".db3" && ext != ".mcap")
      return refuse(fmt::format("holds {}, which is not part of a bag", entry.path().filename().string()));
  }
  return {};
}
}  // namespace

Status Rosbag2Writer::check_destination(const fs::path& dir) { return check_replaceable(dir); }

Result<std::unique_ptr<Rosbag2Writer>> Rosbag2Writer::create(const fs::path& dir) {
  if (auto st = check_replaceable(dir); !st) return st.error();
  auto impl = std::make_unique<Impl>();
  impl->dir = dir;
  const fs::path parent = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
  impl->temp_dir = parent / fmt::format(".{}.partial{}", dir.filename().string(), ::getpid());
  std::error_code ec;
  fs::remove_all(impl->temp_dir, ec);
  fs::create_directories(impl->temp_dir, ec);
  if (ec) return BadInput(fmt::format("{}: cannot create the bag folder: {}", dir.string(), ec.message()));
  impl->db_path = impl->temp_dir / (dir.filename().string() + "_0.db3");
  if (sqlite3_open_v2(impl->db_path.c_str(), &impl->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK)
    return impl->sql_error("creating the database");
  Status st = impl->exec(
      "PRAGMA journal_mode=MEMORY; PRAGMA synchronous=OFF;"
      "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);"
      "INSERT INTO schema VALUES (3, 'humble');"
      "CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,metadata TEXT NOT NULL);"
      "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,serialization_format TEXT NOT NULL,"
      "offered_qos_profiles TEXT NOT NULL);"
      "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
      "CREATE INDEX timestamp_idx ON messages (timestamp ASC);"
      "BEGIN TRANSACTION;");
  if (!st) return st.error();
  if (sqlite3_prepare_v2(impl->db, "INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)", -1, &impl->insert,
                         nullptr) != SQLITE_OK)
    return impl->sql_error("preparing the insert");
  return std::unique_ptr<Rosbag2Writer>(new Rosbag2Writer(std::move(impl)));
}

Result<int> Rosbag2Writer::add_topic(const std::string& name, const std::string& type) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(impl_->db, "INSERT INTO topics (id, name, type, serialization_format, offered_qos_profiles) "
                                    "VALUES (?, ?, ?, 'cdr', '')", -1, &s, nullptr) != SQLITE_OK)
    return impl_->sql_error("preparing a topic");
  const int id = static_cast<int>(impl_->topics.size()) + 1;
  sqlite3_bind_int(s, 1, id);
  sqlite3_bind_text(s, 2, name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s, 3, type.c_str(), -1, SQLITE_TRANSIENT);
  const int rc = sqlite3_step(s);
  sqlite3_finalize(s);
  if (rc != SQLITE_DONE) return impl_->sql_error("adding topic " + name);
  impl_->topics.push_back({name, type, 0});
  return id;
}

Status Rosbag2Writer::write(int topic, std::int64_t log_time_ns, const std::vector<std::uint8_t>& cdr) {
  if (topic < 1 || topic > static_cast<int>(impl_->topics.size())) return BadInput(fmt::format("rosbag2 writer: no topic {}", topic));
  sqlite3_stmt* s = impl_->insert;
  sqlite3_reset(s);
  sqlite3_bind_int(s, 1, topic);
  sqlite3_bind_int64(s, 2, log_time_ns);
  sqlite3_bind_blob(s, 3, cdr.data(), static_cast<int>(cdr.size()), SQLITE_TRANSIENT);
  if (sqlite3_step(s) != SQLITE_DONE) return impl_->sql_error("writing a message");
  ++impl_->topics[static_cast<std::size_t>(topic - 1)].count;
  ++impl_->count;
  impl_->start_ns = std::min(impl_->start_ns, log_time_ns);
  impl_->end_ns = std::max(impl_->end_ns, log_time_ns);
  return {};
}

Status Rosbag2Writer::close() {
  Impl& m = *impl_;
  if (auto st = m.exec("COMMIT;"); !st) return st;
  m.release();
  const std::int64_t start = m.count > 0 ? m.start_ns : 0, duration = m.count > 0 ? m.end_ns - m.start_ns : 0;
  const std::string db_name = m.db_path.filename().string();
  auto st = write_file_atomic(m.temp_dir / "metadata.yaml", [&](std::ostream& out) {
    out << fmt::format("rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n  duration:\n"
                       "    nanoseconds: {}\n  starting_time:\n    nanoseconds_since_epoch: {}\n  message_count: {}\n"
                       "  topics_with_message_count:\n", duration, start, m.count);
    for (const auto& t : m.topics)
      out << fmt::format("    - topic_metadata:\n        name: {}\n        type: {}\n        serialization_format: cdr\n"
                         "        offered_qos_profiles: \"\"\n      message_count: {}\n", t.name, t.type, t.count);
    out << fmt::format("  compression_format: \"\"\n  compression_mode: \"\"\n  relative_file_paths:\n    - {}\n  files:\n"
                       "    - path: {}\n      starting_time:\n        nanoseconds_since_epoch: {}\n      duration:\n"
                       "        nanoseconds: {}\n      message_count: {}\n", db_name, db_name, start, duration, m.count);
    return Status{};
  });
  if (!st) return st;
  // The database is named after the folder: renaming the folder keeps metadata.yaml true.
  if (auto s = check_replaceable(m.dir); !s) return s;
  std::error_code ec;
  fs::remove_all(m.dir, ec);
  fs::rename(m.temp_dir, m.dir, ec);
  if (ec) return BadInput(fmt::format("{}: cannot move the bag folder into place: {}", m.dir.string(), ec.message()));
  m.closed = true;
  return {};
}

}  // namespace texgrid::formats::rosbag
