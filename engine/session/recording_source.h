#pragma once

#include <functional>
#include <memory>
#include <string>

#include "common/result.h"
#include "session/recording_player.h"

namespace lidarmap::session {

struct RecordingSourceOptions {
  double speed = 1.0;      // 1 = real time; <= 0 = as fast as possible (RecordingPlayer::setSpeed)
  bool loop = false;       // start again at the end
  std::string scan_topic;  // bags with several LaserScan topics
  // Fraction read (0..1); return false to cancel the opening. Called on the opening thread.
  std::function<bool(double)> progress;
};

// Reads a recording (ROS 1 bag or CARMEN log, told by content; see io::openRecording) into memory
// and returns a player over it, not started. Fails with a message naming the file when it cannot
// be read, has no scans, or the opening was cancelled.
Result<std::unique_ptr<RecordingPlayer>> openRecordingSource(
    const std::string& path, const RecordingSourceOptions& options = {});

}  // namespace lidarmap::session
