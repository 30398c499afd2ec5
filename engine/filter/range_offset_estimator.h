#pragma once

#include <cstddef>
#include <cmath>
#include <cstdint>
#include <vector>

#include "common/result.h"
#include "scan/laser_scan.h"

namespace lidarmap::filter {

// Estimates a scanner's systematic range error (a constant offset b added to every reading; the
// LMS100's datasheet allows +-30 mm per device) from the scans alone, without a target at a known
// distance.
//
// Idea: a straight wall at distance d along the normal angle alpha has the true range
// r(phi) = d / cos(phi - alpha); the device reports r(phi) + b. Scan-to-map matching cannot see b
// (the map is drawn with it), but the offset bends the wall: along the normal a reading lands at
// d + b cos(phi - alpha), so a wall seen over a wide span of angles comes out curved towards the
// scanner for b < 0. Fitting (d, alpha, b) to each straight stretch of a scan in range space (where
// the noise is) measures b; stretches seen over a narrow span say little and get little weight
// (their information on b, after d and alpha are eliminated, is small). The estimate is the
// information-weighted mean of the stretches seen so far within `window` of their weighted
// median, so that stretches that are not flat walls (round furniture, people, a staircase of
// pixels: their curvature reads as an offset) do not pull it while they are fewer than half.
struct RangeOffsetEstimatorOptions {
  int min_points = 40;         // readings of a stretch that is used
  double min_span = 0.35;      // rad, angular span of a stretch
  double max_incidence = 1.2;  // rad, readings more oblique to the wall than this are left out
  double max_deviation = 0.05; // m, a stretch splits where a reading is farther from its line
  double max_rms = 0.03;       // m, a stretch with a larger range residual is not a flat wall
  double limit = 0.1;          // m, a stretch's own estimate beyond this is refused
  // m, an estimate beyond this is not applied: the scans do not fit the model of a constant
  // offset (the datasheet's bound is 30 mm; a real LMS1xx at 1.3 m from its walls, where the
  // error depends on the angle of incidence, reads as -48 mm).
  double max_offset = 0.035;
  double window = 0.01;        // m, stretches this far from the median count
  // Information on b (1/m^2) before the estimate counts as ready: 1/(2 mm)^2.
  double ready_information = 1.0 / (0.002 * 0.002);
};

class RangeOffsetEstimator {
 public:
  explicit RangeOffsetEstimator(RangeOffsetEstimatorOptions options = {});
  static Status validate(const RangeOffsetEstimatorOptions& options);

  // Adds the straight stretches of one scan as the device gave it (no offset applied). Returns
  // how many stretches it used.
  int add(const LaserScan& scan);

  // Once enough stretches were seen (standard deviation below ~2 mm) and the estimate is
  // within max_offset.
  bool ready() const { return confident() && plausible(); }
  bool confident() const { return information_ >= options_.ready_information; }
  bool plausible() const { return std::abs(offset_) <= options_.max_offset; }
  // The estimate, m (0 before any stretch): subtract it from every reading.
  double offset() const;
  // Its standard deviation, m (infinite before any stretch).
  double stddev() const;
  uint64_t stretches() const { return stretches_; }
  uint64_t rejected() const { return rejected_; }

  const RangeOffsetEstimatorOptions& options() const { return options_; }

 private:
  struct Fit {
    double b = 0.0;
    double information = 0.0;  // 1 / var(b)
    double rms = 0.0;
  };
  // Fits d, alpha and b to readings [begin, end) of the scan that lie on one line.
  bool fitStretch(const LaserScan& scan, std::size_t begin, std::size_t end, Fit* fit);
  void splitAndFit(const LaserScan& scan, std::size_t begin, std::size_t end, int* used);

  RangeOffsetEstimatorOptions options_;
  // The stretches' information on b and information * b, summed in bins of kBin over
  // [-limit, limit].
  static constexpr double kBin = 0.0005;
  std::vector<double> bin_information_, bin_weighted_;
  void update();  // offset_ and information_ from the bins
  double information_ = 0.0;  // of the stretches within the window
  double offset_ = 0.0;
  uint64_t stretches_ = 0;
  uint64_t rejected_ = 0;
};

}  // namespace lidarmap::filter
