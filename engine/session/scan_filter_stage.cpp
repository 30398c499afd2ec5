#include "session/scan_filter_stage.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace lidarmap::session {

namespace {

bool sameOptions(const filter::RangeOffsetEstimatorOptions& a,
                 const filter::RangeOffsetEstimatorOptions& b) {
  return a.min_points == b.min_points && a.min_span == b.min_span &&
         a.max_incidence == b.max_incidence && a.max_deviation == b.max_deviation &&
         a.max_rms == b.max_rms && a.limit == b.limit && a.max_offset == b.max_offset &&
         a.window == b.window &&
         a.ready_information == b.ready_information;
}

}  // namespace

Status validate(const ScanFilterOptions& options) {
  if (!std::isfinite(options.range_offset) || std::abs(options.range_offset) > 0.5)
    return Status::failure("range offset must be within +-0.5 m, got " +
                           std::to_string(options.range_offset));
  if (options.estimate_range_offset) {
    if (Status s = filter::RangeOffsetEstimator::validate(options.range_offset_options); !s)
      return s;
  }
  if (options.range_gate) {
    if (Status s = filter::RangeGate::validate(options.range_gate_options); !s)
      return Status::failure("range gate: " + s.error());
  }
  if (options.mean_filter) {
    if (Status s = filter::MeanFilter::validate(options.mean_filter_options); !s)
      return Status::failure("mean filter: " + s.error());
  }
  return Status::success();
}

ScanFilterStage::ScanFilterStage(const ScanFilterOptions& options) {
  if (Status s = setOptions(options); !s) throw std::invalid_argument(s.error());
}

Status ScanFilterStage::setOptions(const ScanFilterOptions& options) {
  if (Status s = validate(options); !s) return s;
  // A new estimate only when the estimator's own options change.
  if (!options.estimate_range_offset) {
    offset_estimator_.reset();
  } else if (!offset_estimator_ || !options_.estimate_range_offset ||
             !sameOptions(options_.range_offset_options, options.range_offset_options)) {
    offset_estimator_.emplace(options.range_offset_options);
  }
  options_ = options;
  gate_.reset();
  if (options.range_gate) gate_.emplace(options.range_gate_options);
  stats_.averaged += static_cast<uint64_t>(stats_.window);  // the window is discarded
  stats_.window = 0;
  mean_.reset();
  if (options.mean_filter) mean_.emplace(options.mean_filter_options);
  return Status::success();
}

std::optional<LaserScan> ScanFilterStage::process(LaserScan scan) {
  ++stats_.scans_in;
  stats_.last_gated = 0;
  double offset_m = options_.range_offset;
  stats_.range_offset_std = 0.0;
  if (offset_estimator_) {
    offset_estimator_->add(scan);
    stats_.offset_stretches = offset_estimator_->stretches();
    stats_.offset_estimate = offset_estimator_->offset();
    stats_.offset_implausible =
        offset_estimator_->confident() && !offset_estimator_->plausible();
    if (offset_estimator_->ready()) {
      offset_m = offset_estimator_->offset();
      stats_.range_offset_std = offset_estimator_->stddev();
    }
  }
  stats_.range_offset = offset_m;
  if (offset_m != 0.0) {
    const float offset = static_cast<float>(offset_m);
    for (float& r : scan.ranges)
      if (r > 0.0f && std::isfinite(r)) r = std::max(r - offset, 0.001f);
  }
  if (gate_) {
    stats_.last_gated = gate_->apply(scan);
    stats_.gated_readings += stats_.last_gated;
  }
  if (!mean_) {
    ++stats_.passed_on;
    return scan;
  }
  const int before = mean_->windowSize();
  std::optional<LaserScan> out = mean_->add(scan);
  const int after = mean_->windowSize();
  if (out) {
    ++stats_.passed_on;
    // Device mode empties its window with an output; a geometry change restarts it with this
    // scan. Either way the scans that left the window went into this output or were dropped
    // from the average: everything but the one passed on counts as averaged.
    if (options_.mean_filter_options.mode == filter::MeanFilterOptions::kDevice)
      stats_.averaged += static_cast<uint64_t>(before + 1 - after - 1);
  } else if (after <= before) {
    // A geometry change restarted the window with this scan: the old window is discarded.
    stats_.averaged += static_cast<uint64_t>(before + 1 - after);
  }
  stats_.window =
      options_.mean_filter_options.mode == filter::MeanFilterOptions::kDevice ? after : 0;
  return out;
}

}  // namespace lidarmap::session
