// rosbag2's sqlite3 storage (rosbag2_storage_default_plugins): tables `topics(id, name, type,
// serialization_format, ...)` and `messages(id, topic_id, timestamp, data)`, timestamp in ns since the
// epoch when the recorder received the message. Opened read-only through Debian's libsqlite3.
#include <fmt/format.h>
#include <sqlite3.h>

#include <map>

#include "formats/rosbag/bag.hpp"

namespace texgrid::formats::rosbag {
namespace {

struct DbCloser {
  void operator()(sqlite3* db) const { sqlite3_close(db); }
};
struct StatementFinalizer {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Db = std::unique_ptr<sqlite3, DbCloser>;
using Statement = std::unique_ptr<sqlite3_stmt, StatementFinalizer>;

class SqliteBag : public Bag {
 public:
  SqliteBag(Db db, std::filesystem::path path) : db_(std::move(db)), path_(std::move(path)) {}
  Status open();
  const std::vector<BagTopic>& topics() const override { return topics_; }
  std::vector<std::filesystem::path> files() const override { return {path_}; }
  Status read(const std::set<std::string>& topics, const MessageVisitor& visit) const override;

 private:
  Error sql_error(const std::string& doing) const {
    return BadInput(fmt::format("{}: {}: {} (sqlite3)", path_.string(), doing, sqlite3_errmsg(db_.get())));
  }
  Result<Statement> prepare(const std::string& sql) const {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_.get(), sql.c_str(), -1, &s, nullptr) != SQLITE_OK) return sql_error("preparing '" + sql + "'");
    return Statement(s);
  }
  Db db_;
  std::filesystem::path path_;
  std::vector<BagTopic> topics_;
  std::map<std::int64_t, std::size_t> topic_index_;  ///< topics.id -> topics_ index
};

std::string column_text(sqlite3_stmt* s, int column) {
  const auto* text = sqlite3_column_text(s, column);
  return text ? reinterpret_cast<const char*>(text) : "";
}

Status SqliteBag::open() {
  auto topics = prepare("SELECT id, name, type, serialization_format FROM topics ORDER BY id");
  if (!topics) return topics.error();
  int rc = SQLITE_ROW;
  while ((rc = sqlite3_step(topics->get())) == SQLITE_ROW) {
    BagTopic t;
    t.name = column_text(topics->get(), 1);
    t.type = column_text(topics->get(), 2);
    t.encoding = column_text(topics->get(), 3);
    t.wire = t.encoding == "ros1" ? Wire::kRos1 : Wire::kCdr;
    topic_index_[sqlite3_column_int64(topics->get(), 0)] = topics_.size();
    topics_.push_back(std::move(t));
  }
  if (rc != SQLITE_DONE) return sql_error("reading the topics table");
  auto counts = prepare("SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages GROUP BY topic_id");
  if (!counts) return counts.error();
  bool any = false;
  while ((rc = sqlite3_step(counts->get())) == SQLITE_ROW) {
    const std::int64_t id = sqlite3_column_int64(counts->get(), 0);
    const auto topic = topic_index_.find(id);
    if (topic == topic_index_.end())
      return BadInput(fmt::format("{}: messages table: topic_id {} is not in the topics table", path_.string(), id));
    topics_[topic->second].count = static_cast<std::uint64_t>(sqlite3_column_int64(counts->get(), 1));
    const std::int64_t lo = sqlite3_column_int64(counts->get(), 2), hi = sqlite3_column_int64(counts->get(), 3);
    start_ns = any ? std::min(start_ns, lo) : lo;
    end_ns = any ? std::max(end_ns, hi) : hi;
    any = true;
  }
  if (rc != SQLITE_DONE) return sql_error("counting the messages");
  return {};
}

Status SqliteBag::read(const std::set<std::string>& topics, const MessageVisitor& visit) const {
  std::string ids;
  for (const auto& [id, index] : topic_index_) {
    if (!topics.empty() && !topics.count(topics_[index].name)) continue;
    ids += (ids.empty() ? "" : ",") + std::to_string(id);
  }
  if (ids.empty()) return {};
  auto rows = prepare("SELECT id, topic_id, timestamp, data FROM messages WHERE topic_id IN (" + ids +
                      ") ORDER BY timestamp, id");
  if (!rows) return rows.error();
  int rc = SQLITE_ROW;
  while ((rc = sqlite3_step(rows->get())) == SQLITE_ROW) {
    sqlite3_stmt* s = rows->get();
    const auto* blob = static_cast<const std::uint8_t*>(sqlite3_column_blob(s, 3));
    const int size = sqlite3_column_bytes(s, 3);
    BagMessage m;
    m.topic = &topics_[topic_index_.at(sqlite3_column_int64(s, 1))];
    m.log_time_ns = sqlite3_column_int64(s, 2);
    m.data = std::span<const std::uint8_t>(blob, blob ? static_cast<std::size_t>(size) : 0);
    m.place = fmt::format("{}: messages row id {}", path_.string(), sqlite3_column_int64(s, 0));
    if (auto st = visit(m); !st) return st;
  }
  if (rc != SQLITE_DONE) return sql_error("reading the messages");
  return {};
}

}  // namespace

Result<std::unique_ptr<Bag>> open_sqlite_bag(const std::filesystem::path& db3) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(db3, ec)) return BadInput(fmt::format("{}: no such file", db3.string()));
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(db3.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr);
  Db db(raw);
  if (rc != SQLITE_OK) return BadInput(fmt::format("{}: cannot open as sqlite3: {}", db3.string(), raw ? sqlite3_errmsg(raw) : "out of memory"));
  auto bag = std::make_unique<SqliteBag>(std::move(db), db3);
  if (auto st = bag->open(); !st) return st.error();
  return std::unique_ptr<Bag>(std::move(bag));
}

}  // namespace texgrid::formats::rosbag
