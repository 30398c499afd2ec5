#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "common/result.h"
#include "scan/laser_scan.h"
#include "sensor/cola_framer.h"
#include "sensor/lms100_types.h"
#include "sensor/scan_data_telegram.h"
#include "sensor/tcp_socket.h"

namespace lidarmap::sensor {

enum class ClientState { kDisconnected, kConnecting, kConfiguring, kStreaming, kReconnecting, kError };
const char* toString(ClientState s);

// What to set on the device after each (re)connect. Unset fields are left as the device has them.
struct DeviceSettings {
  std::optional<DeviceScanConfig> scan;
  std::optional<MeanFilterConfig> mean_filter;
  std::optional<bool> rssi;
  std::optional<OutputRange> output_range;
  bool save_to_eeprom = false;  // mEEwriteall after applying (once per apply request)
};

struct ClientOptions {
  std::string host = "127.0.0.1";
  uint16_t port = 2111;
  std::chrono::milliseconds connect_timeout{2000};
  std::chrono::milliseconds reply_timeout{3000};
  // No scan for this long while streaming counts as a dead link: reconnect.
  std::chrono::milliseconds silence_timeout{1000};
  // Wait this long for the first scan after (re)configuring: a real LMS100 needs up to ~30 s to
  // settle after a change of frequency or resolution.
  std::chrono::milliseconds startup_timeout{35000};
  std::chrono::milliseconds reconnect_backoff_min{100};
  std::chrono::milliseconds reconnect_backoff_max{5000};
  std::chrono::milliseconds status_poll_interval{1000};  // STlms while streaming; 0 = never
  bool reconnect = true;
  uint32_t access_level = 3;
  uint32_t password = 0xF4724744;
  DeviceSettings settings;
  std::size_t queue_capacity = 4096;  // scans buffered for nextScan(); oldest dropped beyond
};

// A scan as received: the decoded telegram's LaserScan plus the raw payload (for byte-exact
// recordings) and the host receive time.
struct ReceivedScan {
  LaserScan scan;
  std::string raw;          // payload without STX/ETX
  double host_receive = 0;  // s since the epoch, when the telegram was read (scan.stamp is mapped)
};

struct ClientStatus {
  ClientState state = ClientState::kDisconnected;
  std::string message;  // last error or state detail
  uint64_t scans = 0;          // scans received and decoded
  uint64_t dropped = 0;        // gaps in the telegram counter, less the rejected telegrams in them
  uint64_t rejected = 0;       // telegrams that failed to decode or validate
  uint64_t garbage_bytes = 0;  // bytes outside frames
  uint64_t queue_overflows = 0;
  uint64_t reconnects = 0;
  double scan_rate_hz = 0;     // delivered rate, smoothed
  DeviceScanConfig config;     // as read from the device
  MeanFilterConfig mean_filter;
  std::optional<DeviceStatus> device_status;
  std::optional<DeviceIdent> ident;
  // From the latest scan telegram: the device's serial number, its status word (0 ok, 1 error,
  // 2 contamination warning, 4 contamination error; bits may combine) and whether the scans
  // carry an RSSI channel (also set when RSSI output is configured). Unset before the first scan.
  std::optional<uint32_t> serial_number;
  uint32_t telegram_status = 0;
  bool rssi = false;
};

// A CoLa-A client for the SICK LMS100 over TCP (port 2111).
//
// Two ways to use it:
//  * Command API (connect, login, readScanConfig, ...): synchronous, on the caller's thread.
//    Used by `lidarmap-cli config` and by the streaming thread itself.
//  * start(): a background thread connects, logs in, applies `settings`, subscribes to scans and
//    queues them for nextScan(); on silence or a dropped link it reconnects with exponential
//    back-off and re-applies the settings. stop() ends it. Do not mix with the command API.
// Device timestamps (µs since power-up, 32-bit) are mapped to host time (seconds since epoch)
// with the offset of the fastest-arriving scan, so latency jitter does not enter the stamps.
class Lms100Client {
 public:
  explicit Lms100Client(ClientOptions options);
  ~Lms100Client();
  Lms100Client(const Lms100Client&) = delete;
  Lms100Client& operator=(const Lms100Client&) = delete;

  // ---- command API ----
  Status connect();
  void disconnect();
  bool connected() const;
  Status login();
  Result<DeviceIdent> deviceIdent();
  Result<DeviceStatus> readStatus();
  Result<DeviceScanConfig> readScanConfig();
  Result<OutputRange> readOutputRange();
  Result<MeanFilterConfig> readMeanFilter();
  // mLMPsetscancfg; an error code from the device becomes a failure with its readable message.
  Result<DeviceScanConfig> setScanConfig(const DeviceScanConfig& c);
  Status setMeanFilter(const MeanFilterConfig& m);
  Status setScanDataContent(const ScanDataContent& c);
  Status setOutputRange(const OutputRange& r);
  Status saveToEeprom();
  Status run();
  Status startMeasurement();
  Status stopMeasurement();
  Status subscribeScans(bool on);
  // Applies settings: login, set config, mean filter, content, output range, optional EEPROM,
  // Run, LMCstartmeas. Reads back the resulting configuration into status().
  Status configure(const DeviceSettings& s);
  // Reads the next scan telegram (after subscribeScans(true)), skipping other telegrams.
  Result<ReceivedScan> readScan(std::chrono::milliseconds timeout);
  // Sends a request and waits for the reply whose command name matches (an sFA is a failure).
  Result<std::string> request(const std::string& payload, std::string_view expect_name);

  // ---- streaming ----
  void start();
  void stop();
  bool running() const { return running_; }
  // Waits up to `timeout` for the next queued scan.
  std::optional<ReceivedScan> nextScan(std::chrono::milliseconds timeout);
  // Asks the streaming thread to apply new settings (it stops streaming, applies, restarts). The
  // future holds the outcome. Settings are kept for later reconnects.
  std::future<Status> applySettings(const DeviceSettings& s);
  ClientStatus status() const;
  // Called on the streaming thread whenever the state changes.
  void setStateCallback(std::function<void(const ClientStatus&)> cb);
  const ClientOptions& options() const { return options_; }

 private:
  enum class SessionEnd { kStopped, kRetry, kFatal };
  void streamLoop();
  SessionEnd streamSession();  // one connected session
  void setState(ClientState s, const std::string& message = {});
  Result<std::string> readFrame(std::chrono::steady_clock::time_point deadline);
  void handleFrame(std::string payload);  // scans and unsolicited replies while streaming
  void handleScanFrame(std::string payload, double host_now);
  double mapDeviceTime(uint32_t device_us, double host_s);

  ClientOptions options_;
  TcpSocket socket_;
  cola::Framer framer_;

  mutable std::mutex mutex_;  // guards status_, queue_, pending_
  std::condition_variable queue_cv_;
  std::deque<ReceivedScan> queue_;
  ClientStatus status_;
  std::function<void(const ClientStatus&)> state_cb_;
  struct PendingApply {
    DeviceSettings settings;
    std::promise<Status> promise;
  };
  std::deque<std::shared_ptr<PendingApply>> pending_;

  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_requested_{false};
  std::condition_variable stop_cv_;

  // Streaming-thread state.
  bool streaming_ = false;  // frames that are scans go to the queue
  std::optional<OutputRange> expected_range_;
  std::chrono::steady_clock::time_point last_scan_time_{};
  uint64_t session_scans_ = 0;
  std::optional<uint32_t> last_telegram_counter_;
  uint64_t rejected_since_scan_ = 0;  // scan telegrams rejected since the last good one
  std::optional<double> time_offset_;  // host_s - device_s, minimum seen
  uint32_t last_device_us_ = 0;
  uint64_t device_wraps_ = 0;
  std::chrono::steady_clock::time_point last_rate_time_{};
  double rate_window_count_ = 0;
};

}  // namespace lidarmap::sensor
