#pragma once

#include <functional>
#include <string>

#include "common/result.h"
#include "io/recording.h"

namespace lidarmap::io {

struct OpenOptions {
  std::string scan_topic;                 // bags with several LaserScan topics
  std::function<bool(double)> progress;   // fraction read; return false to cancel
};

// Opens any recording the program reads: a ROS 1 bag (ours or anyone's, also unindexed or cut
// short, also PATH.active left by a crash) or a CARMEN log. The format is told by content.
Result<Recording> openRecording(const std::string& path, const OpenOptions& options = {});

// Writes a recording as a ROS 1 bag (scans, raw telegrams, odometry and ground truth).
Status writeRosBag(const Recording& recording, const std::string& path);

// A one-paragraph summary for `lidarmap-cli info` and the GUI: format, topics, scans, duration,
// beams, field of view, angular step, range limits, odometry present, issues.
std::string describeRecording(const Recording& recording);

}  // namespace lidarmap::io
