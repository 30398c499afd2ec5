#include "session/scan_filter_stage.h"

#include <stdexcept>
#include <utility>

namespace lidarmap::session {

Status validate(const ScanFilterOptions& options) {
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
