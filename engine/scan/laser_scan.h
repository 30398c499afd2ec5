#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace lidarmap {

// One 2D laser scan in the robot frame: x forward, y left, angles counter-clockwise from x.
// Ranges are in metres; 0 means "no return" (as the LMS100 reports it). A range is valid when it
// lies inside [range_min, range_max].
struct LaserScan {
  double stamp = 0.0;         // host time of the first beam, s (epoch or replay clock)
  double device_stamp = 0.0;  // device time since power-up of the first beam, s (0 if unknown)
  uint32_t scan_counter = 0;  // device scan counter (16 bit on the LMS100)
  uint32_t telegram_counter = 0;

  float angle_min = 0.0f;        // rad, angle of beam 0
  float angle_increment = 0.0f;  // rad, between beams
  float time_increment = 0.0f;   // s, between beams
  float scan_time = 0.0f;        // s, between scans
  float range_min = 0.5f;        // m
  float range_max = 20.0f;       // m

  std::vector<float> ranges;       // m
  std::vector<float> intensities;  // RSSI, empty when not transmitted

  std::size_t size() const { return ranges.size(); }
  float angle(std::size_t i) const { return angle_min + angle_increment * static_cast<float>(i); }
  float angleMax() const {
    return ranges.empty() ? angle_min : angle(ranges.size() - 1);
  }
  bool valid(std::size_t i) const {
    const float r = ranges[i];
    return std::isfinite(r) && r >= range_min && r <= range_max;
  }
  std::size_t validCount() const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < ranges.size(); ++i) n += valid(i) ? 1 : 0;
    return n;
  }
};

}  // namespace lidarmap
