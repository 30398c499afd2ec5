#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "common/result.h"
#include "io/chunk_codec.h"
#include "io/recording.h"

namespace lidarmap::io {

// Topic names LidarMap records (the writers write them; the readers recognise them).
inline constexpr const char* kScanTopic = "/scan";
inline constexpr const char* kTelegramTopic = "/lms100/telegram";   // std_msgs/String, raw CoLa-A
inline constexpr const char* kDeviceConfigTopic = "/lms100/config"; // std_msgs/String
inline constexpr const char* kOdometryTopic = "/odom";              // nav_msgs/Odometry
inline constexpr const char* kGroundTruthTopic = "/ground_truth";   // nav_msgs/Odometry

// The formats LidarMap writes.
enum class RecordingFormat {
  kAuto,    // from the file name: .mcap -> kMcap, .db3 -> kSqlite, anything else -> kRos1
  kRos1,    // ROS 1 bag (librosbag-storage), uncompressed 64 KiB chunks
  kMcap,    // ROS 2 bag as one MCAP file (CDR messages, ros2msg schemas), chunked and compressed
  kSqlite,  // ROS 2 bag in rosbag2's SQLite storage (.db3)
};
RecordingFormat formatForPath(const std::string& path);
// "ros1" / "bag", "mcap", "sqlite" / "db3"; nullopt otherwise.
std::optional<RecordingFormat> parseRecordingFormat(const std::string& name);
const char* formatName(RecordingFormat f);  // "ROS 1 bag", "MCAP", "SQLite (.db3)"

struct RecordingWriterOptions {
  RecordingFormat format = RecordingFormat::kAuto;
  // MCAP chunks: kZstd (default), kLz4Frame or kNone.
  ChunkCompression compression = ChunkCompression::kZstd;
  std::string frame_id = "laser";
  // Chunk size: what a crash can lose at most is the open chunk (64 KiB is ~0.25 s at 50 Hz with
  // raw telegrams).
  uint32_t chunk_bytes = 64 * 1024;
  // Scans waiting for the disk; beyond this, scans are dropped and counted (the sensor thread
  // never blocks on the disk) ...
  std::size_t queue_capacity = 3000;
  // ... unless this is set (offline conversion): then write() waits for room.
  bool block_when_full = false;
};

struct RecordingWriterStats {
  uint64_t scans_written = 0;
  uint64_t scans_dropped = 0;  // queue full: the disk is slower than the sensor
  uint64_t poses_written = 0;
  std::size_t queue_high_water = 0;
  std::string error;  // the first write error, if any
};

// Where a RecordingWriter's thread puts what it is given, in one format. Not thread-safe.
class RecordingSink {
 public:
  virtual ~RecordingSink() = default;
  // The scan with its telegram and per-scan poses, all at `record_time` (s).
  virtual Status scan(const RecordedScan& s, double record_time) = 0;
  virtual Status odometry(const PoseSample& p) = 0;
  virtual Status groundTruth(const PoseSample& p) = 0;
  virtual Status deviceConfig(double stamp, const std::string& text) = 0;
  // Writes indexes and closes the file (still under its .active name).
  virtual Status close() = 0;
};

// Records scans, raw telegrams, device configuration, odometry and ground truth (topics above)
// on a writer thread of its own, in the chosen format. The file is written as PATH.active and
// renamed to PATH by close(), so a finished recording never looks half-written; a crashed one
// stays PATH.active and opens with openRecording (all but its last chunk).
class RecordingWriter {
 public:
  ~RecordingWriter();
  static Result<std::unique_ptr<RecordingWriter>> open(const std::string& path,
                                                       RecordingWriterOptions options = {});

  // Queue without blocking; false when the queue was full and the item was dropped.
  bool write(const RecordedScan& scan);
  bool writeOdometry(const PoseSample& p);
  bool writeGroundTruth(const PoseSample& p);
  bool writeDeviceConfig(double stamp, const std::string& text);

  // Flushes the queue, writes the index and renames PATH.active to PATH.
  Status close();
  RecordingWriterStats stats() const;
  const std::string& path() const { return path_; }
  RecordingFormat format() const { return options_.format; }

 private:
  RecordingWriter() = default;
  bool enqueue(std::function<Status(RecordingSink&)> job, bool is_scan);
  void run();

  std::string path_;
  RecordingWriterOptions options_;
  std::unique_ptr<RecordingSink> sink_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::condition_variable room_;
  std::deque<std::function<Status(RecordingSink&)>> queue_;
  std::size_t queued_scans_ = 0;
  bool closing_ = false;
  bool closed_ = false;
  RecordingWriterStats stats_;
  std::thread thread_;
};

// The ROS 1 sink (ros_bag_writer.cpp, the only file with librosbag-storage headers).
Result<std::unique_ptr<RecordingSink>> openRos1Sink(const std::string& path, const RecordingWriterOptions& o);

}  // namespace lidarmap::io
