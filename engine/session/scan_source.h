#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "common/result.h"
#include "scan/laser_scan.h"

namespace lidarmap::session {

// What a scan source reports about itself, for the status bar and the CLI.
struct SourceStatus {
  std::string state;    // "streaming", "reconnecting", "finished", ...
  std::string message;  // last error or detail, empty when fine
  bool connected = false;
  bool finished = false;     // no more scans will come (end of a recording)
  uint64_t scans = 0;        // scans delivered
  uint64_t dropped = 0;      // scans lost before they reached us (counter gaps)
  uint64_t rejected = 0;     // telegrams or records that failed to decode
  double scan_rate_hz = 0;   // delivered rate
};

// Anything that produces laser scans one at a time: the live LMS100 client, the built-in emulator
// through the client, a recording, the simulator. Implementations are used from one thread (the
// mapping worker); status() may be called from any thread.
class ScanSource {
 public:
  virtual ~ScanSource() = default;
  virtual Status start() = 0;
  virtual void stop() = 0;
  // Waits up to `timeout` for the next scan; nullopt on timeout or when finished.
  virtual std::optional<LaserScan> next(std::chrono::milliseconds timeout) = 0;
  virtual SourceStatus status() const = 0;
  virtual std::string describe() const = 0;  // "LMS100 at 127.0.0.1:2111"
};

}  // namespace lidarmap::session
