#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "common/result.h"
#include "scan/laser_scan.h"

namespace lidarmap::filter {

struct MeanFilterOptions {
  enum Mode {
    // One averaged scan per `scans` inputs, then start over: what the LMS100's own mean filter
    // does (it lowers the output rate by the same factor).
    kDevice,
    // One output per input: the mean over the last `scans` inputs (fewer at the start).
    kSliding,
  };
  int scans = 10;  // window length, 2..100 (the LMS100 accepts 2..100)
  Mode mode = kDevice;
};

// Per-beam mean of a scan stream, the statistical-error reduction of the thesis
// (thesis-lidar-mapping-2016, section 4: x̄ = 1/N Σ x_i per beam over N scans).
//
// A beam's mean is over the readings that returned: a reading counts when it is non-zero and
// valid() in its own scan; a beam with no such reading in the window reads 0 (no return).
// Intensities are averaged over the same readings when every scan of the window has them.
// Each output carries the stamp, counters and range limits of the newest scan in the window (the
// moment the mean became available; output stamps never run ahead of the inputs). Device mode
// multiplies scan_time by `scans`.
//
// A scan whose beam count, angle_min or angle_increment differs from the window's clears the
// window and starts a new one with it.
//
// Cost O(beams) per scan: running sums, the sliding window subtracting the scan that leaves.
// The sums are exact, not merely close (a sum of at most 100 floats of at least 2^-16 m and below
// 80 m fits in a double's 53-bit mantissa), so the running mean does not drift.
class MeanFilter {
 public:
  // Throws std::invalid_argument with validate()'s message on bad options.
  explicit MeanFilter(const MeanFilterOptions& options);

  // Checks the options: a message naming the field when out of range.
  static Status validate(const MeanFilterOptions& options);

  // Adds a scan; returns the averaged scan when one is due (device: every `scans`-th input of a
  // window; sliding: every input).
  std::optional<LaserScan> add(const LaserScan& scan);
  // Forgets the window.
  void reset();

  // Scans in the current window.
  int windowSize() const { return filled_; }
  const MeanFilterOptions& options() const { return options_; }

 private:
  bool sameGeometry(const LaserScan& scan) const;
  void accumulate(const LaserScan& scan, int sign);
  LaserScan mean(const LaserScan& newest) const;

  const MeanFilterOptions options_;
  std::size_t beams_ = 0;
  float angle_min_ = 0.0f, angle_increment_ = 0.0f;
  std::vector<double> range_sum_;
  std::vector<double> intensity_sum_;
  std::vector<int> count_;     // readings in the sums, per beam
  int filled_ = 0;             // scans in the window
  int without_intensity_ = 0;  // scans in the window that have no intensities
  // Sliding mode: the window's scans, oldest at head_.
  std::vector<LaserScan> ring_;
  std::size_t head_ = 0;
};

}  // namespace lidarmap::filter
