#pragma once

#include <chrono>
#include <cstdint>
#include <future>
#include <optional>
#include <string>

#include "sensor/lms100_client.h"
#include "session/scan_source.h"
#include "session/sensor_control.h"

namespace lidarmap::session {

// Maps the client's status to what a scan source reports. `connected` means streaming; `dropped`
// counts every scan that never reached the caller: telegram counter gaps plus scans the client's
// queue had to discard.
SourceStatus toSourceStatus(const sensor::ClientStatus& status);

// A live SICK LMS100 (or anything that speaks its CoLa-A protocol) as a scan source. The client
// streams on its own thread, reconnecting on silence or a dropped link; next() takes scans from
// its queue. start() does not wait for the connection: connection problems show in status().
class Lms100Source : public ScanSource, public SensorControl {
 public:
  // Connects to host:port (2111 is the device's CoLa-A port) and applies `settings` after each
  // (re)connect; unset fields of the settings are left as the device has them.
  Lms100Source(std::string host, uint16_t port, sensor::DeviceSettings settings = {});
  // Full control over timeouts, back-off and queueing.
  explicit Lms100Source(sensor::ClientOptions options);
  ~Lms100Source() override;
  Lms100Source(const Lms100Source&) = delete;
  Lms100Source& operator=(const Lms100Source&) = delete;

  Status start() override;
  void stop() override;
  std::optional<LaserScan> next(std::chrono::milliseconds timeout) override;
  SourceStatus status() const override;
  std::string describe() const override;  // "LMS100 at 192.168.0.1:2111"

  // Applies new device settings while streaming (see Lms100Client::applySettings).
  std::future<Status> applySettings(const sensor::DeviceSettings& settings) override;
  // The full client status (device configuration, ident, reconnects...). Any thread.
  sensor::ClientStatus clientStatus() const override;
  std::optional<sensor::ReceivedScan> nextReceived(std::chrono::milliseconds timeout) override;

 private:
  sensor::Lms100Client client_;
};

}  // namespace lidarmap::session
