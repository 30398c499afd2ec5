#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"
#include "scan/laser_scan.h"
#include "sensor/lms100_types.h"

namespace lidarmap::sensor::cola {

// One channel of measured values (DIST1..DIST5, RSSI1..RSSI5), 16- or 8-bit.
struct Channel {
  std::string content;          // "DIST1", "RSSI1", ...
  float scale_factor = 1.0f;    // sent as hex float
  float scale_offset = 0.0f;    // sent as hex float
  int32_t start_angle = 0;      // 1/10000 deg, device frame
  uint32_t angular_step = 0;    // 1/10000 deg
  std::vector<uint32_t> values;  // raw values (mm for DIST, remission for RSSI)
};

struct Encoder {
  uint32_t position = 0;  // ticks
  uint32_t speed = 0;     // ticks/mm
};

struct PositionBlock {
  float x = 0, y = 0, z = 0, x_rot = 0, y_rot = 0, z_rot = 0;
  uint32_t rotation_type = 0;
};

struct TimeBlock {
  uint32_t year = 0, month = 0, day = 0, hour = 0, minute = 0, second = 0, microsecond = 0;
};

struct EventBlock {
  std::string type;  // "FDIN"
  uint32_t encoder_position = 0;
  uint32_t time_us = 0;
  int32_t angular_position = 0;
};

// The LMDscandata telegram (sSN event or sRA poll reply) with every block it can carry.
struct ScanDataTelegram {
  std::string command_type = "sSN";  // "sSN" or "sRA"
  uint32_t version = 1;
  uint32_t device_number = 1;
  uint32_t serial_number = 0;
  uint32_t device_status[2] = {0, 0};  // 0 0 ok; 0 1 error; 0 2/0 4 contamination warning/error
  uint32_t telegram_counter = 0;
  uint32_t scan_counter = 0;
  uint32_t time_since_startup_us = 0;
  uint32_t time_of_transmission_us = 0;
  uint32_t input_status[2] = {0, 0};
  uint32_t output_status[2] = {0, 0};
  uint32_t reserved = 0;
  uint32_t scan_frequency = 5000;          // 1/100 Hz
  uint32_t measurement_frequency = 360;    // 100 Hz units
  std::vector<Encoder> encoders;           // 0..3
  std::vector<Channel> channels16;         // 0..5
  std::vector<Channel> channels8;          // 0..5
  std::optional<PositionBlock> position;
  std::optional<std::string> device_name;  // 0..16 chars
  std::optional<std::string> comment;      // 0..128 chars
  std::optional<TimeBlock> time;
  std::optional<EventBlock> event;

  // The first DIST channel, or nullptr.
  const Channel* distance() const;
  // The RSSI channel (16- or 8-bit) matching DIST1, or nullptr.
  const Channel* remission() const;
};

// Limits a valid LMS1xx scan respects.
inline constexpr uint32_t kMaxBeams = 1081;

// Decodes the payload of an sSN/sRA LMDscandata telegram (without STX/ETX). Structural errors
// (missing fields, bad numbers, counts over the limits, trailing garbage) give a failure naming
// the field. Semantic checks are in validate().
Result<ScanDataTelegram> decodeScanData(std::string_view payload);

// Semantic validation of a decoded scan: 1..1081 values; RSSI count equal to DIST count; and, if
// `expected` is given, the step and count match the configured output range. Returns "" when ok,
// else the reason.
std::string validate(const ScanDataTelegram& t, const OutputRange* expected = nullptr);

// Encodes a telegram as the device sends it (hex numbers, no leading zeros).
std::string encodeScanData(const ScanDataTelegram& t);

// Converts to a LaserScan in the robot frame: device angle a (1/10000 deg) maps to robot angle
// a/10000 deg - 90 deg; ranges are value * scale_factor / 1000 + scale_offset metres (0 stays 0:
// no return). Intensities come from the RSSI channel when present.
LaserScan toLaserScan(const ScanDataTelegram& t);

// The telegram an LMS100 would send for a scan given in the robot frame: DIST1 in mm (rounded;
// 0 = no return), RSSI1 when the scan has intensities, device angles = robot angles + 90 deg.
// Counters and the device clock are the caller's.
ScanDataTelegram telegramFromScan(const LaserScan& scan, uint32_t serial_number, uint32_t telegram_counter,
                                  uint32_t scan_counter, uint32_t device_time_us);

}  // namespace lidarmap::sensor::cola
