#include "sensor/lms100_types.h"

#include <cstdio>

namespace lidarmap::sensor {

std::string DeviceScanConfig::describe() const {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%g Hz, %g deg, %g..%g deg, %d beams", frequencyHz(),
                resolutionDeg(), startDeg(), stopDeg(), beamCount());
  return buf;
}

std::string describe(SetScanConfigError e) {
  switch (e) {
    case SetScanConfigError::kOk: return "no error";
    case SetScanConfigError::kInvalidFrequency: return "invalid scan frequency";
    case SetScanConfigError::kInvalidResolution: return "invalid angular resolution";
    case SetScanConfigError::kInvalidFrequencyAndResolution:
      return "invalid combination of scan frequency and angular resolution";
    case SetScanConfigError::kInvalidScanArea: return "invalid scan area (start/stop angle)";
    case SetScanConfigError::kOther: return "other error";
  }
  return "unknown error code " + std::to_string(static_cast<int>(e));
}

SetScanConfigError validateScanConfig(const DeviceScanConfig& c) {
  const bool freq_ok = c.frequency == 2500 || c.frequency == 5000;
  const bool res_ok = c.resolution == 2500 || c.resolution == 5000;
  if (!freq_ok && !res_ok) return SetScanConfigError::kInvalidFrequencyAndResolution;
  if (!freq_ok) return SetScanConfigError::kInvalidFrequency;
  if (!res_ok) return SetScanConfigError::kInvalidResolution;
  // 50 Hz runs at 0.5 deg only (the LMS100 datasheet: 0.25 deg needs 25 Hz).
  if (c.frequency == 5000 && c.resolution == 2500) return SetScanConfigError::kInvalidFrequencyAndResolution;
  if (c.start_angle < -450000 || c.stop_angle > 2250000 || c.start_angle >= c.stop_angle) {
    return SetScanConfigError::kInvalidScanArea;
  }
  return SetScanConfigError::kOk;
}

std::string describe(DeviceState s) {
  switch (s) {
    case DeviceState::kUndefined: return "undefined";
    case DeviceState::kInitialisation: return "initialisation";
    case DeviceState::kConfiguration: return "configuration";
    case DeviceState::kIdle: return "idle";
    case DeviceState::kRotating: return "rotating";
    case DeviceState::kInPreparation: return "in preparation";
    case DeviceState::kReady: return "ready";
    case DeviceState::kMeasurement: return "measurement";
  }
  return "unknown state " + std::to_string(static_cast<int>(s));
}

}  // namespace lidarmap::sensor
