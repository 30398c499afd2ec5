#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "scan/laser_scan.h"
#include "session/scan_source.h"

namespace lidarmap::session {

// What the mapping session has produced so far, as one immutable value. Snapshots cross threads
// as std::shared_ptr<const Snapshot>; a viewer compares `version` (and the identity of the shared
// parts) to skip what has not changed. Heavy parts are shared pointers so that consecutive
// snapshots share them without copying; later issues add the map image, the costmap layers, the
// pose and trajectory, and the detected objects the same way.
struct Snapshot {
  uint64_t version = 0;  // increases by one whenever anything below changes; 0 = nothing yet

  // The latest scan in the robot frame; nullptr before the first one. The pointer changes only
  // when a new scan arrived, so `scan.get()` identifies it.
  std::shared_ptr<const LaserScan> scan;
  uint64_t scan_index = 0;  // 1-based number of `scan` in this session (0: none)

  SourceStatus source_status;  // as the source reported it at the last step
  std::string source;          // the source's description, e.g. "LMS100 at 192.168.0.1:2111"

  // Session statistics.
  double scans_per_second = 0;  // scans the session processed per second, over the last second
  uint64_t dropped = 0;         // scans lost before they reached the session (source's count)
  uint64_t total_scans = 0;     // scans the session processed
  bool running = false;         // the session has a started source that is not finished
};

}  // namespace lidarmap::session
