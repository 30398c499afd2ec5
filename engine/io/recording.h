#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geometry/pose2d.h"
#include "io/scan_list.h"
#include "scan/laser_scan.h"

namespace lidarmap::io {

// A pose at a time: wheel odometry or ground truth (s, m, rad).
struct PoseSample {
  double stamp = 0.0;
  Pose2D pose;
};

// What a reader could not use, reported, never silently dropped.
struct ReadIssue {
  uint64_t line_or_record = 0;  // 1-based line (text formats) or record index (bags); 0 = file
  std::string message;          // "malformed FLASER: 180 ranges declared, 179 present"
};

// A recording, whatever format it came from: its scans in memory or streamed from the file
// (ScanList), its pose streams and what the reader reported.
struct Recording {
  std::string format;       // "carmen", "rosbag", "mcap", "sqlite3"
  std::string path;
  std::string scan_topic;   // the topic the scans came from (bags), "FLASER"/"ROBOTLASER1" (CARMEN)
  ScanList scans;
  std::vector<PoseSample> odometry;      // the odometry stream (ODOM lines, nav_msgs/Odometry)
  std::vector<PoseSample> ground_truth;  // simulator ground truth
  std::string device_config;  // free text of the device configuration when recorded live
  std::vector<ReadIssue> issues;  // skipped lines/records with reasons (capped, see skipped)
  uint64_t skipped = 0;           // how many lines/records were skipped in all
  bool truncated = false;         // the file ended in the middle of a record

  // Seconds from the first to the last scan (streamed: decoded once).
  double duration() const { return scans.duration(); }
};

// Readers keep at most this many issues with their text; `skipped` counts them all.
inline constexpr std::size_t kMaxReportedIssues = 100;

inline void addIssue(Recording& r, uint64_t where, std::string message) {
  ++r.skipped;
  if (r.issues.size() < kMaxReportedIssues) r.issues.push_back({where, std::move(message)});
}

}  // namespace lidarmap::io
