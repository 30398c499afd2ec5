#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <vector>

#include "scan/laser_scan.h"

namespace lidarmap::detect::testing {

constexpr double kHalfDegree = M_PI / 360.0;

// A hand-made scan: beams from `angle_min` (rad) in steps of `step` (rad), one per range (m,
// 0 = no return), limits 0.5..20 m as on the LMS100.
inline LaserScan makeScan(std::vector<float> ranges, double angle_min = 0.0,
                          double step = kHalfDegree) {
  LaserScan s;
  s.angle_min = static_cast<float>(angle_min);
  s.angle_increment = static_cast<float>(step);
  s.scan_time = 0.02f;
  s.range_min = 0.5f;
  s.range_max = 20.0f;
  s.ranges = std::move(ranges);
  return s;
}

// A scan of `count` beams whose range at beam angle a (rad) is range_at(a).
inline LaserScan scanOf(std::size_t count, double angle_min, double step,
                        const std::function<double(double)>& range_at) {
  std::vector<float> ranges(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double a = static_cast<double>(static_cast<float>(angle_min)) +
                     static_cast<double>(i) * static_cast<double>(static_cast<float>(step));
    ranges[i] = static_cast<float>(range_at(a));
  }
  return makeScan(std::move(ranges), angle_min, step);
}

// Range at beam angle a to the line x = d (a wall d metres ahead), 0 when the beam misses it.
inline double wallAhead(double d, double a) {
  const double c = std::cos(a);
  return c > 1e-9 ? d / c : 0.0;
}

}  // namespace lidarmap::detect::testing
