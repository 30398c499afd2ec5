#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "detect/object_detector.h"
#include "sim/noise_model.h"

namespace lidarmap::detect {

// The detection measurement of issue 6: how often single table legs are found at each range,
// on simulated scans (engine/sim) with the LMS100 datasheet noise.
//
// Scene: a 30 m × 30 m room centred on the scanner (its walls are 15 m away or more, behind
// every leg and beyond range_max in the corners) with one leg of leg_radius at each range,
// spread over bearings −60°..+60° so that no leg hides another and every pair is far more than
// match_distance apart. The scanner stands at the origin; for each scan its heading is drawn
// uniformly within ±one angular step, so the beams fall at a random phase across each leg (a
// standing scanner would otherwise hit a leg the same way every time, a robot that moves does
// not). Each seed is another device: another systematic error and another noise stream.
//
// A (scan, leg) pair counts as found when some detected object's centre (any shape) lies within
// match_distance of the leg's true centre; its position error is the distance to the nearest
// such centre. Pure point beams: the simulator has no beam divergence.
struct LegRecallOptions {
  std::vector<double> ranges = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};  // m, one leg each
  double leg_radius = 0.020;                                     // m, the lab's 40 mm legs
  double angle_increment = M_PI / 360.0;                         // rad (0.5°)
  double scan_period = 0.02;                                     // s (50 Hz at 0.5°)
  int scans_per_seed = 50;
  std::vector<uint64_t> seeds = {1, 2, 3, 4};  // 4 × 50 = 200 scans
  double match_distance = 0.10;                // m
  sim::NoiseModel noise;                       // the datasheet's: 12 mm σ, ±30 mm systematic
  ObjectDetectorOptions detector;
};

struct LegRecallRow {
  double range = 0.0;           // m, of the leg's centre
  double min_detectable = 0.0;  // m, minDetectableSizeAtRange(range, angle_increment)
  // Expected fraction of scans in which at least one beam hits the leg with a random beam phase:
  // min(1, angular width / step), the angular width being 2·asin(radius / range).
  double expected_hit_fraction = 0.0;
  int pairs = 0;            // (scan, leg) pairs
  int found = 0;            // of them found
  double recall = 0.0;      // found / pairs
  double mean_error = 0.0;  // m, mean position error over the found pairs (0 if none)
  double max_error = 0.0;   // m
};

struct LegRecallResult {
  std::vector<LegRecallRow> rows;  // in the order of options.ranges
  // Round objects per scan farther than match_distance from every leg (false positives).
  double spurious_round_per_scan = 0.0;
  int scans = 0;
};

// Runs the measurement; deterministic for given options. Throws std::invalid_argument on an
// empty range list or a range closer than 2 leg radii or beyond the noise model's range_max.
LegRecallResult measureLegRecall(const LegRecallOptions& options);

}  // namespace lidarmap::detect
