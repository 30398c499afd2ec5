#pragma once

#include <cmath>
#include <vector>

#include "common/result.h"
#include "detect/scan_segment.h"
#include "scan/laser_scan.h"

namespace lidarmap::detect {

struct ScanSegmenterOptions {
  // rad; the smallest incidence angle (between beam and surface) at which a surface still comes
  // out as one segment; 10° is the usual choice with this rule. Surfaces seen more obliquely break
  // up, the price of a threshold that lets a leg come out on its own in front of a wall.
  double lambda = 10.0 * M_PI / 180.0;
  // m; the range noise of one reading: the LMS100 datasheet's statistical error (1 sigma).
  double sigma_r = 0.012;
  // Segments with fewer points are dropped. 1 keeps single-beam segments: a 40 mm leg at 4.3 m
  // with a 0.5° step (beam spacing 37.5 mm) is hit by one beam only on most scans, and dropping
  // those would lose it exactly where the thesis' minimum-detectable-object argument says it is
  // still seen. ScanSegment::singlePoint() marks them instead.
  int min_points = 1;
};

// Splits a scan into segments at range discontinuities with the adaptive breakpoint rule of
// Borges & Aldon ("Line extraction in 2D range images for mobile robotics", J. Intelligent and
// Robotic Systems 40, 2004): consecutive hit points p_{i−1}, p_i belong to the same segment when
//   |p_i − p_{i−1}| ≤ d_max = r_{i−1}·sin(Δφ) / sin(λ − Δφ) + 3·σ_r,
// with Δφ the angular step. The first term is how far apart the two points would be on a surface
// seen at incidence λ from range r_{i−1}; it grows with range and with the step, so a far wall
// stays in one piece while a near leg separates from the wall behind it. The 3σ_r term keeps
// range noise from breaking a surface seen square on.
//
// A beam without a valid return (range 0, or outside the scan's [range_min, range_max]) ends the
// current segment: the segmenter never bridges a gap.
class ScanSegmenter {
 public:
  // Throws std::invalid_argument with validate()'s message on bad options.
  explicit ScanSegmenter(const ScanSegmenterOptions& options = {});

  // Checks the options: 0 < lambda < 90°, sigma_r >= 0, min_points >= 1 (messages name the key).
  static Status validate(const ScanSegmenterOptions& options);

  // The breakpoint distance d_max (m) after a reading at range `previous_range` (m) for an
  // angular step `angle_increment` (rad). Infinite when the step is not below lambda (every
  // surface counts as steep then: nothing is split by distance).
  double breakDistance(double previous_range, double angle_increment) const;

  // The scan's segments in beam order.
  std::vector<ScanSegment> segment(const LaserScan& scan) const;

  const ScanSegmenterOptions& options() const { return options_; }

 private:
  const ScanSegmenterOptions options_;
};

}  // namespace lidarmap::detect
