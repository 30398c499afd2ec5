#include "io/ros2_sqlite.h"

#include <sqlite3.h>

#include <cstring>
#include <fstream>
#include <map>
#include <mutex>

#include "io/bag_contents.h"

namespace lidarmap::io {
namespace {

std::string sqliteError(sqlite3* db) { return db ? sqlite3_errmsg(db) : "out of memory"; }

// Message bytes by row id, from the database (one prepared statement, under a lock).
class SqlitePayloads : public PayloadSource {
 public:
  SqlitePayloads(sqlite3* db, sqlite3_stmt* select) : db_(db), select_(select) {}
  ~SqlitePayloads() override {
    sqlite3_finalize(select_);
    sqlite3_close(db_);
  }
  bool payload(const MessageRef& ref, std::string& out) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    sqlite3_reset(select_);
    sqlite3_bind_int64(select_, 1, static_cast<sqlite3_int64>(ref.pos));
    if (sqlite3_step(select_) != SQLITE_ROW) return false;
    const void* p = sqlite3_column_blob(select_, 0);
    const int n = sqlite3_column_bytes(select_, 0);
    out.assign(static_cast<const char*>(p ? p : ""), static_cast<std::size_t>(n));
    return true;
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* select_;
  mutable std::mutex mutex_;
};

}  // namespace

bool looksLikeSqlite(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char b[16] = {};
  in.read(b, 16);
  return in.gcount() == 16 && std::memcmp(b, "SQLite format 3", 16) == 0;
}

Result<Recording> readRos2Sqlite(const std::string& path, const SqliteReadOptions& options) {
  using R = Result<Recording>;
  if (!looksLikeSqlite(path)) return R::failure(path + " is not an SQLite database");
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    const std::string e = sqliteError(db);
    sqlite3_close(db);
    return R::failure("cannot open " + path + ": " + e);
  }
  auto fail = [&](const std::string& why) {
    sqlite3_close(db);
    return R::failure(path + ": " + why);
  };
  BagContents contents(MessageDialect::kCdr);
  std::map<int64_t, uint32_t> topic_ids;
  {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT id, name, type, serialization_format FROM topics", -1, &st, nullptr) != SQLITE_OK) {
      const std::string e = sqliteError(db);
      sqlite3_finalize(st);
      return fail("not a ROS 2 bag (no topics table: " + e + ")");
    }
    while (sqlite3_step(st) == SQLITE_ROW) {
      auto text = [&](int col) {
        const unsigned char* t = sqlite3_column_text(st, col);
        return std::string(t ? reinterpret_cast<const char*>(t) : "");
      };
      std::string type = text(2);
      if (text(3) != "cdr") type += " [" + text(3) + "]";
      topic_ids[sqlite3_column_int64(st, 0)] = contents.topic(text(1), type);
    }
    sqlite3_finalize(st);
  }
  int64_t total = 0;
  {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT count(*) FROM messages", -1, &st, nullptr) != SQLITE_OK) {
      const std::string e = sqliteError(db);
      sqlite3_finalize(st);
      return fail("not a ROS 2 bag (no messages table: " + e + ")");
    }
    if (sqlite3_step(st) == SQLITE_ROW) total = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
  }
  // Row ids for every message; the bytes only for the small ones decoded now (poses, config).
  sqlite3_stmt* st = nullptr;
  const char* sql =
      "SELECT id, topic_id, timestamp, CASE WHEN topic_id IN (SELECT value FROM json_each(?1)) THEN data END "
      "FROM messages";
  std::string eager = "[";
  for (const auto& [id, t] : topic_ids) {
    if (BagContents::eager(contents.use(t))) eager += (eager.size() > 1 ? "," : "") + std::to_string(id);
  }
  eager += "]";
  if (sqlite3_prepare_v2(db, sql, -1, &st, nullptr) != SQLITE_OK) {
    const std::string e = sqliteError(db);
    sqlite3_finalize(st);
    return fail("not a ROS 2 bag (messages table: " + e + ")");
  }
  sqlite3_bind_text(st, 1, eager.c_str(), -1, SQLITE_TRANSIENT);
  uint64_t row = 0;
  int rc;
  bool cancelled = false;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    ++row;
    const int64_t id = sqlite3_column_int64(st, 0);
    auto t = topic_ids.find(sqlite3_column_int64(st, 1));
    const int64_t stamp = sqlite3_column_int64(st, 2);
    if (t == topic_ids.end()) {
      contents.issue(row, "message on an unknown topic id skipped");
      continue;
    }
    MessageRef ref{static_cast<uint64_t>(id), 0, -1};
    const void* p = sqlite3_column_blob(st, 3);
    const int n = sqlite3_column_bytes(st, 3);
    contents.add(t->second, static_cast<uint64_t>(std::max<int64_t>(0, stamp)), ref,
                 std::string_view(static_cast<const char*>(p ? p : ""), static_cast<std::size_t>(n)), row);
    if (options.progress && row % 1024 == 0 && !options.progress(total > 0 ? static_cast<double>(row) / total : 0)) {
      cancelled = true;
      break;
    }
  }
  if (rc != SQLITE_DONE && rc != SQLITE_ROW) {
    contents.truncated = true;
    contents.issue(row, "the database is damaged after row " + std::to_string(row) + ": " + sqliteError(db));
  }
  sqlite3_finalize(st);
  if (cancelled) {
    sqlite3_close(db);
    return R::failure("cancelled");
  }
  sqlite3_stmt* select = nullptr;
  if (sqlite3_prepare_v2(db, "SELECT data FROM messages WHERE id = ?1", -1, &select, nullptr) != SQLITE_OK) {
    return fail(sqliteError(db));
  }
  auto payloads = std::make_shared<SqlitePayloads>(db, select);  // owns db from here
  return contents.finish({"sqlite3", path, options.scan_topic}, std::move(payloads));
}

SqliteBagWriter::~SqliteBagWriter() { (void)close(); }

Status SqliteBagWriter::exec(const char* sql) {
  char* msg = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &msg) != SQLITE_OK) {
    if (error_.empty()) error_ = "writing " + path_ + " failed: " + (msg ? msg : "?");
    sqlite3_free(msg);
    return Status::failure(error_);
  }
  return Status::success();
}

Result<std::unique_ptr<SqliteBagWriter>> SqliteBagWriter::open(const std::string& path, int batch) {
  using R = Result<std::unique_ptr<SqliteBagWriter>>;
  std::unique_ptr<SqliteBagWriter> w(new SqliteBagWriter());
  w->path_ = path;
  w->batch_ = std::max(1, batch);
  std::remove(path.c_str());
  if (sqlite3_open_v2(path.c_str(), &w->db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    return R::failure("cannot write " + path + ": " + sqliteError(w->db_));
  }
  // rosbag2's layout (schema version 3, as Humble to Jazzy write it).
  const Status st = w->exec(
      "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;"
      "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);"
      "INSERT INTO schema VALUES (3, 'humble');"
      "CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, metadata TEXT NOT NULL);"
      "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
      "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
      "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL, "
      "data BLOB NOT NULL);"
      "CREATE INDEX timestamp_idx ON messages (timestamp ASC);");
  if (!st) return R::failure(st.error());
  if (sqlite3_prepare_v2(w->db_, "INSERT INTO messages (topic_id, timestamp, data) VALUES (?1, ?2, ?3)", -1,
                         &w->insert_, nullptr) != SQLITE_OK) {
    return R::failure("cannot write " + path + ": " + sqliteError(w->db_));
  }
  return R(std::move(w));
}

int64_t SqliteBagWriter::addTopic(const std::string& name, const std::string& type) {
  const int64_t id = next_topic_++;
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db_, "INSERT INTO topics VALUES (?1, ?2, ?3, 'cdr', '')", -1, &st, nullptr);
  sqlite3_bind_int64(st, 1, id);
  sqlite3_bind_text(st, 2, name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st, 3, type.c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(st) != SQLITE_DONE && error_.empty()) error_ = "writing " + path_ + " failed: " + sqliteError(db_);
  sqlite3_finalize(st);
  return id;
}

Status SqliteBagWriter::write(int64_t topic, uint64_t time_ns, const std::string& data) {
  if (!db_) return Status::failure("the SQLite writer is closed");
  if (!error_.empty()) return Status::failure(error_);
  if (in_batch_ == 0 && !exec("BEGIN")) return Status::failure(error_);
  sqlite3_reset(insert_);
  sqlite3_bind_int64(insert_, 1, topic);
  sqlite3_bind_int64(insert_, 2, static_cast<sqlite3_int64>(time_ns));
  sqlite3_bind_blob(insert_, 3, data.data(), static_cast<int>(data.size()), SQLITE_STATIC);
  if (sqlite3_step(insert_) != SQLITE_DONE) {
    error_ = "writing " + path_ + " failed: " + sqliteError(db_);
    return Status::failure(error_);
  }
  ++in_batch_;
  return Status::success();
}

Status SqliteBagWriter::commit() {
  if (in_batch_ < batch_) return Status::success();
  in_batch_ = 0;
  return exec("COMMIT");
}

Status SqliteBagWriter::close() {
  if (!db_) return error_.empty() ? Status::success() : Status::failure(error_);
  if (in_batch_ > 0) exec("COMMIT");
  in_batch_ = 0;
  sqlite3_finalize(insert_);
  insert_ = nullptr;
  exec("PRAGMA wal_checkpoint(TRUNCATE); PRAGMA journal_mode=DELETE;");
  sqlite3_close(db_);
  db_ = nullptr;
  return error_.empty() ? Status::success() : Status::failure(error_);
}

}  // namespace lidarmap::io
