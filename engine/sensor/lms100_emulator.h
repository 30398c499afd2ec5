#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "common/result.h"
#include "io/recording.h"
#include "sensor/lms100_types.h"
#include "sim/simulated_scanner.h"

namespace lidarmap::sensor {

// Faults the emulator can inject, for tests of the client's robustness.
struct EmulatorFaults {
  int64_t drop_link_after_scans = -1;  // close the connection after N scans (once per setting)
  int64_t stall_after_scans = -1;      // stop sending scans after N scans...
  double stall_seconds = 0;            // ...for this long (then resume)
  uint32_t garbage_every = 0;          // send random bytes before every n-th telegram
  bool split_frames = false;           // write telegrams in random small pieces
  bool reject_login = false;           // answer SetAccessMode with 0
  // Corrupt every n-th streamed scan telegram (sSN LMDscandata): it stays well framed and keeps
  // its place in the telegram counter, but its content does not decode or validate. The kinds of
  // MalformedScan take turns, in their order, starting with the first.
  uint32_t malformed_scan_every = 0;
};

// The ways the emulator spoils a scan telegram (EmulatorFaults::malformed_scan_every).
enum class MalformedScan {
  kFieldCount,    // the DIST channel announces one value fewer than it carries (decode fails)
  kNonHexToken,   // a DIST value is not a hex number (decode fails)
  kRssiCount,     // the RSSI channel has one value fewer than DIST (validate fails)
  kStepMismatch,  // the step is twice the configured resolution (validate against the range fails)
  kBeamCount,     // one beam fewer than the configured output range has (likewise)
};
inline constexpr int kMalformedScanKinds = 5;

// Spoils the payload of a valid scan telegram (without STX/ETX) in the given way; the counters
// and the device clock are kept. A payload that does not decode is returned unchanged.
std::string malformScanTelegram(const std::string& payload, MalformedScan kind);

struct EmulatorOptions {
  std::string host = "127.0.0.1";
  uint16_t port = 2111;  // 0: an ephemeral port (see Lms100Emulator::port())
  std::string world = "lab";  // a built-in world name or a map_server yaml
  double speed = 1.0;         // 1 = real time; 2 = twice as fast; 0 = as fast as possible
  sim::SimOptions sim;        // noise, seed, people
  DeviceScanConfig config;    // power-on configuration
  uint32_t serial_number = 0x0A037B9;
  std::string device_name = "LMS10x_FieldEval";
  std::string firmware = "V1.36-21.10.2010";
  EmulatorFaults faults;
  // When set, the emulator serves this recording instead of the simulator: raw telegrams byte for
  // byte when the recording has them, else telegrams encoded from its scans, paced by the
  // recording's stamps (scaled by speed). The scan configuration is the recording's and cannot be
  // changed (mLMPsetscancfg answers error 5 for anything else).
  std::shared_ptr<const io::Recording> recording;
  bool loop = true;  // start the recording again at its end (a device never stops)
};

struct EmulatorStats {
  uint64_t connections = 0;
  uint64_t commands = 0;
  uint64_t scans_sent = 0;      // telegrams sent (after device mean filtering)
  uint64_t malformed_sent = 0;  // of those, spoiled on purpose (malformed_scan_every)
  uint64_t unknown_commands = 0;
  DeviceScanConfig config;
  MeanFilterConfig mean_filter;
  bool rssi = false;
  bool streaming = false;
  bool logged_in = false;
  uint64_t eeprom_writes = 0;
};

// A TCP server that behaves like an LMS100 for the CoLa-A commands LidarMap uses: login,
// scan configuration (accepting the combinations the LMS100 accepts, else the error code),
// LMDscandatacfg, LMPoutputRange, LFPmeanfilter (averaging N scans per beam, zeros excluded, and
// lowering the output rate by N), mEEwriteall, Run, LMCstartmeas/stopmeas, STlms, DeviceIdent,
// and streaming sSN LMDscandata at the configured frequency, with advancing counters and device
// time. Configuration commands need a login (else sFA 1). One client at a time; a new connection
// replaces the old one, as the device's single CoLa port does in practice. Scans come from a
// simulated world (sim::SimulatedScanner) or a recording.
class Lms100Emulator {
 public:
  explicit Lms100Emulator(EmulatorOptions options);
  ~Lms100Emulator();
  Lms100Emulator(const Lms100Emulator&) = delete;
  Lms100Emulator& operator=(const Lms100Emulator&) = delete;

  // Listens and serves on a background thread.
  Status start();
  void stop();
  uint16_t port() const { return port_; }
  // The address it listens on: 127.0.0.1 unless EmulatorOptions::host says otherwise.
  const std::string& address() const { return address_; }
  EmulatorStats stats() const;
  void setFaults(const EmulatorFaults& f);
  // The simulated scanner behind the device (ground truth for tests).
  const sim::SimulatedScanner& scanner() const { return *scanner_; }

 private:
  struct Impl;
  EmulatorOptions options_;
  std::unique_ptr<sim::SimulatedScanner> scanner_;
  std::unique_ptr<Impl> impl_;
  uint16_t port_ = 0;
  std::string address_;
};

}  // namespace lidarmap::sensor
