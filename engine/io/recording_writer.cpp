#include "io/recording_writer.h"

#include <cmath>
#include <cstdio>

#include "io/mcap_writer.h"
#include "io/ros2_sqlite.h"
#include "io/ros_messages.h"

namespace lidarmap::io {
namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

uint64_t toNs(double t) { return t > 0 ? static_cast<uint64_t>(std::llround(t * 1e9)) : 0; }

// ROS 2 bags: the same topics with ROS 2 types, CDR-encoded; `put` stores one message.
class Ros2Sink : public RecordingSink {
 public:
  enum Topic { kScan, kTelegram, kConfig, kOdom, kTruth, kTopics };
  explicit Ros2Sink(std::string frame) : frame_(std::move(frame)) {}

  Status scan(const RecordedScan& rs, double record_time) override {
    Status st = scanMessages(rs, record_time);
    return st ? commit() : st;
  }
  Status scanMessages(const RecordedScan& rs, double record_time) {
    const uint64_t t = record_time > 0 ? toNs(record_time) : toNs(rs.scan.stamp);
    const uint64_t stamp = toNs(rs.scan.stamp);
    Status st = put(kScan, t, stamp, encodeLaserScanCdr(rs.scan, frame_));
    if (st && !rs.raw_telegram.empty()) st = put(kTelegram, t, stamp, encodeStringCdr(rs.raw_telegram));
    if (st && rs.odometry) st = put(kOdom, t, stamp, encodeOdometryCdr({rs.scan.stamp, *rs.odometry}, frame_));
    if (st && rs.truth) st = put(kTruth, t, stamp, encodeOdometryCdr({rs.scan.stamp, *rs.truth}, frame_));
    return st;
  }
  Status odometry(const PoseSample& p) override {
    Status st = put(kOdom, toNs(p.stamp), toNs(p.stamp), encodeOdometryCdr(p, frame_));
    return st ? commit() : st;
  }
  Status groundTruth(const PoseSample& p) override {
    Status st = put(kTruth, toNs(p.stamp), toNs(p.stamp), encodeOdometryCdr(p, frame_));
    return st ? commit() : st;
  }
  Status deviceConfig(double stamp, const std::string& text) override {
    Status st = put(kConfig, toNs(stamp), toNs(stamp), encodeStringCdr(text));
    return st ? commit() : st;
  }

  static const char* topicName(int t) {
    static const char* const names[kTopics] = {kScanTopic, kTelegramTopic, kDeviceConfigTopic, kOdometryTopic,
                                               kGroundTruthTopic};
    return names[t];
  }
  static const char* typeName(int t) {
    static const char* const types[kTopics] = {"sensor_msgs/msg/LaserScan", "std_msgs/msg/String",
                                               "std_msgs/msg/String", "nav_msgs/msg/Odometry",
                                               "nav_msgs/msg/Odometry"};
    return types[t];
  }

 protected:
  virtual Status put(Topic topic, uint64_t log_time, uint64_t stamp, const std::string& cdr) = 0;
  // After each whole scan (with its telegram and poses) or pose.
  virtual Status commit() { return Status::success(); }
  std::string frame_;
};

class McapSink : public Ros2Sink {
 public:
  McapSink(std::unique_ptr<McapWriter> w, std::string frame) : Ros2Sink(std::move(frame)), w_(std::move(w)) {
    const uint16_t scan = w_->addSchema("sensor_msgs/msg/LaserScan", "ros2msg", kLaserScanRos2Msg);
    const uint16_t str = w_->addSchema("std_msgs/msg/String", "ros2msg", kStringRos2Msg);
    const uint16_t odom = w_->addSchema("nav_msgs/msg/Odometry", "ros2msg", kOdometryRos2Msg);
    const uint16_t schema[kTopics] = {scan, str, str, odom, odom};
    // Group 0: scans and telegrams (big); group 1: poses and configuration (read at open).
    for (int t = 0; t < kTopics; ++t) {
      channel_[t] = w_->addChannel(topicName(t), schema[t], "cdr", t == kScan || t == kTelegram ? 0 : 1);
    }
  }
  Status close() override { return w_->close(); }

 protected:
  Status put(Topic topic, uint64_t log_time, uint64_t stamp, const std::string& cdr) override {
    return w_->write(channel_[topic], log_time, stamp, cdr);
  }
  Status commit() override { return w_->commit(); }

 private:
  std::unique_ptr<McapWriter> w_;
  uint16_t channel_[kTopics] = {};
};

class SqliteSink : public Ros2Sink {
 public:
  SqliteSink(std::unique_ptr<SqliteBagWriter> w, std::string frame) : Ros2Sink(std::move(frame)), w_(std::move(w)) {
    for (int t = 0; t < kTopics; ++t) topic_[t] = w_->addTopic(topicName(t), typeName(t));
  }
  Status close() override { return w_->close(); }

 protected:
  Status put(Topic topic, uint64_t log_time, uint64_t, const std::string& cdr) override {
    return w_->write(topic_[topic], log_time, cdr);
  }
  Status commit() override { return w_->commit(); }

 private:
  std::unique_ptr<SqliteBagWriter> w_;
  int64_t topic_[kTopics] = {};
};

}  // namespace

RecordingFormat formatForPath(const std::string& path) {
  std::string p = path;
  if (endsWith(p, ".active")) p.resize(p.size() - 7);
  if (endsWith(p, ".mcap")) return RecordingFormat::kMcap;
  if (endsWith(p, ".db3")) return RecordingFormat::kSqlite;
  return RecordingFormat::kRos1;
}

std::optional<RecordingFormat> parseRecordingFormat(const std::string& name) {
  if (name == "ros1" || name == "bag") return RecordingFormat::kRos1;
  if (name == "mcap") return RecordingFormat::kMcap;
  if (name == "sqlite" || name == "sqlite3" || name == "db3") return RecordingFormat::kSqlite;
  return std::nullopt;
}

const char* formatName(RecordingFormat f) {
  switch (f) {
    case RecordingFormat::kRos1: return "ROS 1 bag";
    case RecordingFormat::kMcap: return "MCAP";
    case RecordingFormat::kSqlite: return "SQLite (.db3)";
    case RecordingFormat::kAuto: break;
  }
  return "auto";
}

RecordingWriter::~RecordingWriter() { (void)close(); }

Result<std::unique_ptr<RecordingWriter>> RecordingWriter::open(const std::string& path, RecordingWriterOptions options) {
  using R = Result<std::unique_ptr<RecordingWriter>>;
  std::unique_ptr<RecordingWriter> w(new RecordingWriter());
  if (options.format == RecordingFormat::kAuto) options.format = formatForPath(path);
  w->path_ = path;
  w->options_ = options;
  const std::string active = path + ".active";
  switch (options.format) {
    case RecordingFormat::kMcap: {
      McapWriterOptions mo;
      mo.compression = options.compression;
      mo.chunk_bytes = options.chunk_bytes;
      auto m = McapWriter::open(active, mo);
      if (!m) return R::failure(m.error());
      w->sink_ = std::make_unique<McapSink>(std::move(m).value(), options.frame_id);
      break;
    }
    case RecordingFormat::kSqlite: {
      auto s = SqliteBagWriter::open(active);
      if (!s) return R::failure(s.error());
      w->sink_ = std::make_unique<SqliteSink>(std::move(s).value(), options.frame_id);
      break;
    }
    default: {
      auto s = openRos1Sink(active, options);
      if (!s) return R::failure(s.error());
      w->sink_ = std::move(s).value();
    }
  }
  w->thread_ = std::thread([raw = w.get()] { raw->run(); });
  return R(std::move(w));
}

bool RecordingWriter::enqueue(std::function<Status(RecordingSink&)> job, bool is_scan) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (closing_) return false;
  if (is_scan && queued_scans_ >= options_.queue_capacity) {
    if (!options_.block_when_full) {
      ++stats_.scans_dropped;
      return false;
    }
    room_.wait(lock, [this] { return queued_scans_ < options_.queue_capacity || closing_; });
    if (closing_) return false;
  }
  queue_.push_back(std::move(job));
  if (is_scan) ++queued_scans_;
  stats_.queue_high_water = std::max(stats_.queue_high_water, queued_scans_);
  cv_.notify_one();
  return true;
}

bool RecordingWriter::write(const RecordedScan& rs) {
  const double record_time = rs.host_stamp > 0 ? rs.host_stamp : rs.scan.stamp;
  return enqueue(
      [this, rs, record_time](RecordingSink& sink) {
        Status st = sink.scan(rs, record_time);
        std::lock_guard<std::mutex> lock(mutex_);
        if (st) ++stats_.scans_written;
        --queued_scans_;
        room_.notify_all();
        return st;
      },
      true);
}

bool RecordingWriter::writeOdometry(const PoseSample& p) {
  return enqueue([this, p](RecordingSink& sink) {
    Status st = sink.odometry(p);
    std::lock_guard<std::mutex> lock(mutex_);
    if (st) ++stats_.poses_written;
    return st;
  }, false);
}

bool RecordingWriter::writeGroundTruth(const PoseSample& p) {
  return enqueue([this, p](RecordingSink& sink) {
    Status st = sink.groundTruth(p);
    std::lock_guard<std::mutex> lock(mutex_);
    if (st) ++stats_.poses_written;
    return st;
  }, false);
}

bool RecordingWriter::writeDeviceConfig(double stamp, const std::string& text) {
  return enqueue([stamp, text](RecordingSink& sink) { return sink.deviceConfig(stamp, text); }, false);
}

void RecordingWriter::run() {
  for (;;) {
    std::function<Status(RecordingSink&)> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return !queue_.empty() || closing_; });
      if (queue_.empty()) return;  // closing and drained
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    const Status st = job(*sink_);
    if (!st) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stats_.error.empty()) stats_.error = st.error();
    }
  }
}

Status RecordingWriter::close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) return stats_.error.empty() ? Status::success() : Status::failure(stats_.error);
    closing_ = true;
    cv_.notify_all();
    room_.notify_all();
  }
  if (thread_.joinable()) thread_.join();
  const Status closed = sink_ ? sink_->close() : Status::success();
  std::lock_guard<std::mutex> lock(mutex_);
  closed_ = true;
  std::string error = closed ? std::string() : closed.error();
  if (error.empty() && stats_.error.empty()) {
    if (std::rename((path_ + ".active").c_str(), path_.c_str()) != 0) {
      error = "cannot rename " + path_ + ".active to " + path_;
    }
  }
  if (!error.empty() && stats_.error.empty()) stats_.error = error;
  return stats_.error.empty() ? Status::success() : Status::failure(stats_.error);
}

RecordingWriterStats RecordingWriter::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace lidarmap::io
