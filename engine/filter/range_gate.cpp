#include "filter/range_gate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lidarmap::filter {

Status RangeGate::validate(const RangeGateOptions& options) {
  if (!std::isfinite(options.min_range) || options.min_range < 0.0) {
    return Status::failure("range gate: min_range must be a finite value >= 0 m, got " +
                           std::to_string(options.min_range));
  }
  if (!std::isfinite(options.max_range) || options.max_range <= options.min_range) {
    return Status::failure("range gate: max_range must be finite and above min_range (" +
                           std::to_string(options.min_range) + " m), got " +
                           std::to_string(options.max_range));
  }
  return Status::success();
}

RangeGate::RangeGate(const RangeGateOptions& options) : options_(options) {
  const Status s = validate(options_);
  if (!s) throw std::invalid_argument(s.error());
}

std::size_t RangeGate::apply(LaserScan& scan) const {
  const float lo = std::max(static_cast<float>(options_.min_range), scan.range_min);
  const float hi = std::min(static_cast<float>(options_.max_range), scan.range_max);
  std::size_t gated = 0;
  for (float& r : scan.ranges) {
    if (r == 0.0f) continue;
    if (std::isfinite(r) && r >= lo && r <= hi) continue;
    r = 0.0f;
    ++gated;
  }
  scan.range_min = lo;
  scan.range_max = hi;
  return gated;
}

}  // namespace lidarmap::filter
