#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "common/result.h"
#include "io/recording.h"

struct sqlite3;
struct sqlite3_stmt;

namespace lidarmap::io {

struct SqliteReadOptions {
  std::string scan_topic;
  std::function<bool(double)> progress;
};

// Opens a ROS 2 bag in rosbag2's SQLite storage (.db3: tables topics and messages, CDR blobs).
// The message ids are indexed at open (and the poses decoded); scans are read from the database
// on demand.
Result<Recording> readRos2Sqlite(const std::string& path, const SqliteReadOptions& options = {});
bool looksLikeSqlite(const std::string& path);

// Writes a rosbag2 SQLite bag (schema version 3 with the metadata table left empty). Messages go
// in transactions of `batch` messages, so a process killed mid-way leaves every committed batch.
class SqliteBagWriter {
 public:
  ~SqliteBagWriter();
  static Result<std::unique_ptr<SqliteBagWriter>> open(const std::string& path, int batch = 64);
  // Returns the topic id.
  int64_t addTopic(const std::string& name, const std::string& type);
  Status write(int64_t topic, uint64_t time_ns, const std::string& data);
  // Commits the open transaction once it holds `batch` messages (between messages that belong
  // together, as McapWriter::commit).
  Status commit();
  Status close();

 private:
  SqliteBagWriter() = default;
  Status exec(const char* sql);
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  int batch_ = 64;
  int in_batch_ = 0;
  int64_t next_topic_ = 1;
  std::string path_;
  std::string error_;
};

}  // namespace lidarmap::io
