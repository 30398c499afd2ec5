#pragma once

#include <chrono>
#include <future>
#include <optional>

#include "common/result.h"
#include "sensor/lms100_client.h"

namespace lidarmap::session {

// What a scan source that is a configurable LMS100 (a live device, or the built-in emulator
// through its client) offers besides scans: the client's full status (identity, device status,
// scan configuration as read back) and a way to change the device settings while streaming.
// applySettings and clientStatus may be called from any thread, nextReceived from the
// source's thread.
class SensorControl {
 public:
  virtual ~SensorControl() = default;
  // Stops streaming, applies `settings` (only the fields that are set), restarts; the future
  // holds the outcome. A failure from the device (e.g. an mLMPsetscancfg error code) is its
  // readable message.
  virtual std::future<Status> applySettings(const sensor::DeviceSettings& settings) = 0;
  virtual sensor::ClientStatus clientStatus() const = 0;
  // What ScanSource::next gives, with the raw telegram and the host receive time (for
  // byte-exact recordings). The session uses this instead of next() for such sources.
  virtual std::optional<sensor::ReceivedScan> nextReceived(std::chrono::milliseconds timeout) = 0;
};

}  // namespace lidarmap::session
