#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <variant>

#include "common/result.h"
#include "io/recording.h"

namespace lidarmap::io {

struct BagWriterOptions {
  std::string frame_id = "laser";
  // Chunk size: what a crash can lose at most is the open chunk (64 KiB is ~0.25 s at 50 Hz with
  // raw telegrams).
  uint32_t chunk_bytes = 64 * 1024;
  // Scans waiting for the disk; beyond this, scans are dropped and counted (the sensor thread
  // never blocks on the disk).
  std::size_t queue_capacity = 3000;
};

struct BagWriterStats {
  uint64_t scans_written = 0;
  uint64_t scans_dropped = 0;  // queue full: the disk is slower than the sensor
  uint64_t poses_written = 0;
  std::size_t queue_high_water = 0;
  std::string error;  // the first write error, if any
};

// Records scans, raw telegrams, device configuration, odometry and ground truth as a ROS 1 bag
// (sensor_msgs/LaserScan on /scan, std_msgs/String on /lms100/telegram and /lms100/config,
// nav_msgs/Odometry on /odom and /ground_truth), on a writer thread of its own.
// The bag is written as PATH.active and renamed to PATH by close(), so a finished recording never
// looks half-written; a crashed one stays PATH.active and opens with readRosBag (all but the last
// chunk).
class RosBagWriter {
 public:
  ~RosBagWriter();
  static Result<std::unique_ptr<RosBagWriter>> open(const std::string& path, BagWriterOptions options = {});

  // Queue without blocking; false when the queue was full and the item was dropped.
  bool write(const RecordedScan& scan);
  bool writeOdometry(const PoseSample& p);
  bool writeGroundTruth(const PoseSample& p);
  bool writeDeviceConfig(double stamp, const std::string& text);

  // Flushes the queue, writes the index and renames PATH.active to PATH.
  Status close();
  BagWriterStats stats() const;
  const std::string& path() const { return path_; }

 private:
  struct Impl;
  RosBagWriter() = default;
  bool enqueue(std::function<void(Impl&)> job, bool is_scan);
  void run();

  std::string path_;
  BagWriterOptions options_;
  std::unique_ptr<Impl> impl_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void(Impl&)>> queue_;
  std::size_t queued_scans_ = 0;
  bool closing_ = false;
  bool closed_ = false;
  BagWriterStats stats_;
  std::thread thread_;
};

}  // namespace lidarmap::io
