#pragma once

#include <functional>
#include <string>

#include "common/result.h"
#include "io/recording.h"
#include "io/recording_writer.h"

namespace lidarmap::io {

struct OpenOptions {
  std::string scan_topic;                 // bags with several LaserScan topics
  std::function<bool(double)> progress;   // fraction read; return false to cancel
};

// Opens any recording the program reads: a ROS 1 bag (ours or anyone's, also unindexed or cut
// short, also PATH.active left by a crash), a ROS 2 bag (an MCAP file, an SQLite .db3, or a bag
// folder with metadata.yaml) or a CARMEN log. The format is told by content. Bags stream their
// scans from the file (Recording::scans), so memory stays bounded whatever their length.
Result<Recording> openRecording(const std::string& path, const OpenOptions& options = {});

// Writes a recording (scans, raw telegrams, odometry and ground truth) in `options.format`
// (kAuto: by the file name's extension). Streams: a recording of hours is never all in memory.
Status writeRecording(const Recording& recording, const std::string& path,
                      RecordingWriterOptions options = {});
// The same as a ROS 1 bag, whatever the name.
Status writeRosBag(const Recording& recording, const std::string& path);

// A one-paragraph summary for `lidarmap-cli info` and the GUI: format, topics, scans, duration,
// beams, field of view, angular step, range limits, odometry present, issues.
std::string describeRecording(const Recording& recording);

}  // namespace lidarmap::io
