#pragma once

#include <functional>
#include <string>

#include "common/result.h"
#include "io/recording.h"

namespace lidarmap::io {

struct McapReadOptions {
  std::string scan_topic;                // as for ROS 1 bags
  std::function<bool(double)> progress;  // fraction indexed; return false to cancel
};

// Opens an MCAP file (ROS 2 bags' default storage; also ROS 1-encoded MCAP). With a summary,
// the chunk indexes and message indexes locate every scan and telegram without decompressing
// their chunks (only chunks holding poses or the device configuration are read at open);
// without one (a recording killed mid-way, a writer that writes none) the file is walked
// record by record up to its last whole record, with a message. Chunks: none, zstd or lz4.
// Scans stream from the file (ScanList), decoded on demand.
Result<Recording> readMcap(const std::string& path, const McapReadOptions& options = {});
// The same on bytes in memory (tests, fuzzing).
Result<Recording> parseMcap(const std::string& bytes, const std::string& name, const McapReadOptions& options = {});

bool looksLikeMcap(const std::string& path);

}  // namespace lidarmap::io
