#pragma once

#include <future>

#include "common/result.h"
#include "sensor/lms100_client.h"

namespace lidarmap::session {

// What a scan source that is a configurable LMS100 (a live device, or the built-in emulator
// through its client) offers besides scans: the client's full status (identity, device status,
// scan configuration as read back) and a way to change the device settings while streaming.
// Both may be called from any thread.
class SensorControl {
 public:
  virtual ~SensorControl() = default;
  // Stops streaming, applies `settings` (only the fields that are set), restarts; the future
  // holds the outcome. A failure from the device (e.g. an mLMPsetscancfg error code) is its
  // readable message.
  virtual std::future<Status> applySettings(const sensor::DeviceSettings& settings) = 0;
  virtual sensor::ClientStatus clientStatus() const = 0;
};

}  // namespace lidarmap::session
