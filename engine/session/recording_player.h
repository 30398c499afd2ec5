#pragma once

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>

#include "io/recording.h"
#include "session/scan_source.h"

namespace lidarmap::session {

// Plays a recording as a scan source: play, pause, step, seek, and a speed from 0.1x to as fast
// as possible (speed <= 0). Timing follows the recording's stamps. Control methods may be called
// from any thread (the GUI) while next() runs on the worker.
class RecordingPlayer : public ScanSource {
 public:
  explicit RecordingPlayer(std::shared_ptr<const io::Recording> recording, double speed = 1.0);

  Status start() override;
  void stop() override;
  std::optional<LaserScan> next(std::chrono::milliseconds timeout) override;
  SourceStatus status() const override;
  std::string describe() const override;

  // The full record of the next scan (odometry, truth, raw telegram) — what next() returns,
  // with its companions.
  std::optional<io::RecordedScan> nextRecord(std::chrono::milliseconds timeout);

  void pause();
  void resume();
  bool paused() const;
  // While paused: release the next scan (one).
  void step();
  // Moves to the first scan at or after `t` seconds from the recording's start.
  void seek(double t);
  // Moves to scan `index` (0-based; clamped to size(), which is the end: finished unless
  // looping). While paused nothing is released; step() then plays that scan.
  void seekIndex(std::size_t index);
  // 1.0 = real time; <= 0 = as fast as possible; clamped to [0.1, 1000] otherwise.
  void setSpeed(double speed);
  double speed() const;
  // Seconds from the start of the recording to the next scan to play; and the total.
  double position() const;
  double duration() const;
  std::size_t index() const;
  std::size_t size() const { return recording_->scans.size(); }
  bool finished() const;
  // When set, the player starts again from the beginning at the end.
  void setLoop(bool loop);

  const io::Recording& recording() const { return *recording_; }

 private:
  void rebaseLocked();  // restart the wall clock at the current index
  const io::RecordedScan& pendingLocked();  // the scan at index_, decoded once

  std::shared_ptr<const io::Recording> recording_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::size_t index_ = 0;
  double speed_ = 1.0;
  bool paused_ = false;
  int steps_ = 0;
  bool started_ = false;
  bool stopped_ = false;
  bool loop_ = false;
  uint64_t delivered_ = 0;
  std::chrono::steady_clock::time_point wall_base_;
  double stamp_base_ = 0.0;
  std::optional<io::RecordedScan> pending_;
  std::size_t pending_index_ = 0;
};

}  // namespace lidarmap::session
