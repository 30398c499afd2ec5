#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "common/result.h"
#include "filter/mean_filter.h"
#include "filter/range_gate.h"
#include "filter/range_offset_estimator.h"
#include "scan/laser_scan.h"

namespace lidarmap::session {

// The software filters between the source and the mapper: the range offset (estimated from the
// scans by default: the systematic error of the device), then range gate and mean filter (both
// off by default).
struct ScanFilterOptions {
  // The device's systematic range error (m), subtracted from every reading before the other
  // filters: e.g. the mean error `lidarmap-cli rmse` measures against a wall at a known distance.
  double range_offset = 0.0;
  // Estimate the offset from the scans instead (filter/range_offset_estimator.h): from the
  // bend that an offset gives straight walls. Until the estimate is ready, range_offset holds.
  bool estimate_range_offset = true;
  filter::RangeOffsetEstimatorOptions range_offset_options;
  bool range_gate = false;  // clear readings outside range_gate_options' band
  filter::RangeGateOptions range_gate_options;
  bool mean_filter = false;  // average scans per beam (filter/mean_filter.h)
  filter::MeanFilterOptions mean_filter_options;
};

// Checks the options of the filters that are on; the message names the field.
Status validate(const ScanFilterOptions& options);

// What the stage has done since it was made (or its options last changed, for `window`).
// Every scan that came in is accounted for: it was passed on (`passed_on`, one scan each in
// sliding mode or without the mean filter), averaged into an output of the device-mode mean
// filter (`averaged`), or waits in the filter's window (`window`):
//   scans_in == passed_on + averaged + window, where `averaged` counts the inputs of device-mode
// outputs beyond the first (N-1 per output) and scans a new option set threw out of the window.
struct ScanFilterStats {
  uint64_t scans_in = 0;
  uint64_t passed_on = 0;       // scans handed to the mapper
  uint64_t averaged = 0;        // inputs merged into another scan's output, or discarded windows
  int window = 0;               // scans waiting in the mean filter's window
  uint64_t gated_readings = 0;  // readings the range gate cleared, in all
  std::size_t last_gated = 0;   // ... in the latest scan
  double range_offset = 0.0;    // m, subtracted from the latest scan's readings
  double range_offset_std = 0.0;  // m, the estimate's standard deviation (0: a fixed offset)
  uint64_t offset_stretches = 0;  // straight stretches the estimate is made of
  double offset_estimate = 0.0;   // m, the estimator's latest value, applied or not
  bool offset_implausible = false;  // ... beyond max_offset, so not applied
};

// Range gate, then mean filter (so that the means are over readings the gate accepted).
// One thread (the mapping session's).
class ScanFilterStage {
 public:
  ScanFilterStage() : ScanFilterStage(ScanFilterOptions{}) {}
  // Throws std::invalid_argument on options validate() rejects.
  explicit ScanFilterStage(const ScanFilterOptions& options);

  // New options; the mean filter's window starts empty (its scans count as averaged). Fails,
  // changing nothing, on invalid options.
  Status setOptions(const ScanFilterOptions& options);
  const ScanFilterOptions& options() const { return options_; }

  // The scan for the mapper, or nullopt while the device-mode mean filter collects its window.
  std::optional<LaserScan> process(LaserScan scan);
  const ScanFilterStats& stats() const { return stats_; }

 private:
  ScanFilterOptions options_;
  std::optional<filter::RangeOffsetEstimator> offset_estimator_;
  std::optional<filter::RangeGate> gate_;
  std::optional<filter::MeanFilter> mean_;
  ScanFilterStats stats_;
};

}  // namespace lidarmap::session
