#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>

#include "common/result.h"
#include "session/scan_source.h"
#include "session/snapshot.h"

namespace lidarmap::session {

struct SessionOptions {
  std::chrono::milliseconds rate_window{1000};  // scans per second are counted over this window
};

// The pipeline, one scan at a time: pulls scans from a ScanSource and publishes what it has made
// of them as an immutable Snapshot. This pipeline keeps the latest scan and the
// statistics; filtering, mapping, costmaps and detection join it in later issues.
//
// Threads: start(), stop() and step() belong to one thread (the mapping worker); snapshot() may
// be called from any thread and never waits for a step.
class MappingSession {
 public:
  explicit MappingSession(std::unique_ptr<ScanSource> source, SessionOptions options = {});
  ~MappingSession();  // stops the source
  MappingSession(const MappingSession&) = delete;
  MappingSession& operator=(const MappingSession&) = delete;

  Status start();
  void stop();
  // Waits up to `timeout` for one scan and processes it. Returns true when a scan was processed.
  // The snapshot is renewed when a scan arrived or the source's status changed.
  bool step(std::chrono::milliseconds timeout);
  // The latest snapshot (never null; version 0 before anything happened).
  std::shared_ptr<const Snapshot> snapshot() const;
  // The source reported that no more scans will come.
  bool finished() const { return finished_; }
  bool running() const { return running_; }
  const ScanSource& source() const { return *source_; }

 private:
  using Clock = std::chrono::steady_clock;
  double currentRate(Clock::time_point now);
  void publish(std::shared_ptr<Snapshot> next);

  const SessionOptions options_;
  std::unique_ptr<ScanSource> source_;
  bool running_ = false;
  bool finished_ = false;
  uint64_t total_scans_ = 0;
  std::deque<Clock::time_point> recent_;  // arrival times within the rate window
  Clock::time_point started_at_{};

  mutable std::mutex snapshot_mutex_;  // guards snapshot_ (the pointer, not the value)
  std::shared_ptr<const Snapshot> snapshot_;
};

}  // namespace lidarmap::session
