#pragma once

#include <cstddef>

#include "common/result.h"
#include "scan/laser_scan.h"

namespace lidarmap::filter {

struct RangeGateOptions {
  // m; the LMS100's datasheet operating range is 0.5..20 m
  double min_range = 0.5;
  double max_range = 20.0;
};

// Drops readings outside a range band: too close (the robot's own body, the window of the
// housing) or too far for the mapping to trust.
class RangeGate {
 public:
  // Throws std::invalid_argument with validate()'s message on bad options.
  explicit RangeGate(const RangeGateOptions& options);

  // Checks the options: finite, 0 <= min_range < max_range.
  static Status validate(const RangeGateOptions& options);

  // Sets every reading outside the band to 0 (no return) and returns how many readings that were
  // not 0 it cleared (non-finite readings included). The band is the options' one narrowed to the
  // scan's own [range_min, range_max]: a gate never makes valid what the scan's limits rejected.
  // The scan's range_min/range_max become the band, so afterwards every non-zero reading is
  // valid(). Compares in float, as LaserScan::valid() does.
  std::size_t apply(LaserScan& scan) const;

  const RangeGateOptions& options() const { return options_; }

 private:
  const RangeGateOptions options_;
};

}  // namespace lidarmap::filter
