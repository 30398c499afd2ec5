#pragma once

#include <cstdint>
#include <string>

namespace lidarmap::sensor {

// The scan configuration in the LMS100's own units (exact integers, as on the wire):
// frequency in 1/100 Hz, angles and resolution in 1/10000 degree, device angles -45..225 deg
// with 90 deg straight ahead.
struct DeviceScanConfig {
  uint32_t frequency = 5000;     // 1/100 Hz: 5000 = 50 Hz, 2500 = 25 Hz
  uint32_t resolution = 5000;    // 1/10000 deg: 5000 = 0.5 deg, 2500 = 0.25 deg
  int32_t start_angle = -450000;  // 1/10000 deg
  int32_t stop_angle = 2250000;   // 1/10000 deg

  double frequencyHz() const { return frequency / 100.0; }
  double resolutionDeg() const { return resolution / 10000.0; }
  double startDeg() const { return start_angle / 10000.0; }
  double stopDeg() const { return stop_angle / 10000.0; }
  // Beams from start to stop inclusive (541 at 0.5 deg over 270 deg, 1081 at 0.25 deg).
  int beamCount() const {
    return resolution == 0 ? 0 : static_cast<int>((stop_angle - start_angle) / static_cast<int64_t>(resolution)) + 1;
  }
  bool operator==(const DeviceScanConfig& o) const {
    return frequency == o.frequency && resolution == o.resolution &&
           start_angle == o.start_angle && stop_angle == o.stop_angle;
  }
  bool operator!=(const DeviceScanConfig& o) const { return !(*this == o); }
  std::string describe() const;  // "50 Hz, 0.5 deg, -45..225 deg, 541 beams"
};

// Error codes of the mLMPsetscancfg reply.
enum class SetScanConfigError : int {
  kOk = 0,
  kInvalidFrequency = 1,
  kInvalidResolution = 2,
  kInvalidFrequencyAndResolution = 3,
  kInvalidScanArea = 4,
  kOther = 5,
};
std::string describe(SetScanConfigError e);

// Checks a configuration against what the LMS100 accepts: 25 Hz with 0.25 or 0.5 deg, 50 Hz with
// 0.5 deg, start >= -45, stop <= 225, start < stop. Returns kOk or the code the device answers.
SetScanConfigError validateScanConfig(const DeviceScanConfig& c);

// The device mean filter (LFPmeanfilter): averages `scans` scans (2..100) per beam.
struct MeanFilterConfig {
  bool enabled = false;
  uint32_t scans = 2;
  bool operator==(const MeanFilterConfig& o) const {
    return enabled == o.enabled && (!enabled || scans == o.scans);
  }
};

// LMPoutputRange: the sector that is transmitted (may be narrower than the scan).
struct OutputRange {
  uint32_t resolution = 5000;
  int32_t start_angle = -450000;
  int32_t stop_angle = 2250000;
  bool operator==(const OutputRange& o) const {
    return resolution == o.resolution && start_angle == o.start_angle && stop_angle == o.stop_angle;
  }
};

// STlms device states 0..7.
enum class DeviceState : int {
  kUndefined = 0,
  kInitialisation = 1,
  kConfiguration = 2,
  kIdle = 3,
  kRotating = 4,
  kInPreparation = 5,
  kReady = 6,
  kMeasurement = 7,
};
std::string describe(DeviceState s);

// The STlms reply.
struct DeviceStatus {
  DeviceState state = DeviceState::kUndefined;
  bool temperature_out_of_range = false;
  std::string time;  // "00:00:00" as the device reports it
  std::string date;  // "01.01.06"
  uint32_t led1 = 0, led2 = 0, led3 = 0;
};

// The DeviceIdent reply: device name and firmware version (length-prefixed strings).
struct DeviceIdent {
  std::string name;     // e.g. "LMS10x_FieldEval"
  std::string version;  // e.g. "V1.36-21.10.2010"
};

// LMDscandatacfg: which content the scan telegrams carry. The fields the LMS100 knows.
struct ScanDataContent {
  uint32_t channel = 1;     // output channel 01
  bool remission = false;   // RSSI channel on/off
  uint32_t resolution = 1;  // remission resolution: 0 = 8 bit, 1 = 16 bit
  uint32_t encoder = 0;
  bool position = false;
  bool device_name = false;
  bool comment = false;
  bool time = false;
  uint32_t output_interval = 1;  // every n-th scan
};

}  // namespace lidarmap::sensor
