#pragma once

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "sensor/lms100_client.h"
#include "sensor/lms100_emulator.h"
#include "session/lms100_source.h"
#include "session/scan_source.h"
#include "session/sensor_control.h"
#include "sim/simulated_scanner.h"

namespace lidarmap::session {

struct EmulatedSourceOptions {
  std::string world = "lab";  // a built-in world name (sim::World::builtinNames()) or a map yaml
  double speed = 1.0;         // 1 = real time (50 Hz scans); 0 = as fast as possible
  sim::SimOptions sim;        // noise, seed, people
  sensor::DeviceSettings settings;  // applied by the client after connecting, as on a device
};

// "The built-in emulator": an Lms100Emulator serving a simulated world on 127.0.0.1 (an ephemeral
// port) and an Lms100Client connected to it, so scans take the same path through the protocol
// as those of a real device. Both are created by start() and run on their own threads.
class EmulatedLms100Source : public ScanSource, public SensorControl {
 public:
  explicit EmulatedLms100Source(EmulatedSourceOptions options = {});
  ~EmulatedLms100Source() override;
  EmulatedLms100Source(const EmulatedLms100Source&) = delete;
  EmulatedLms100Source& operator=(const EmulatedLms100Source&) = delete;

  // Starts the emulator, then the client. A world that cannot be loaded is a failure naming it.
  Status start() override;
  void stop() override;
  std::optional<LaserScan> next(std::chrono::milliseconds timeout) override;
  SourceStatus status() const override;
  // "built-in emulator, world lab, 127.0.0.1:40123"
  std::string describe() const override;

  const EmulatedSourceOptions& options() const { return options_; }
  // The emulator's counters; nullopt before start(). Any thread.
  std::optional<sensor::EmulatorStats> emulatorStats() const;
  // The client's side (see SensorControl): before start() the future fails and the status is
  // the disconnected default.
  std::future<Status> applySettings(const sensor::DeviceSettings& settings) override;
  sensor::ClientStatus clientStatus() const override;
  std::optional<sensor::ReceivedScan> nextReceived(std::chrono::milliseconds timeout) override;

 private:
  const EmulatedSourceOptions options_;
  mutable std::mutex mutex_;  // guards the pointers below against status() from other threads
  std::unique_ptr<sensor::Lms100Emulator> emulator_;
  std::unique_ptr<Lms100Source> client_;
  std::string start_error_;
};

}  // namespace lidarmap::session
