#pragma once

#include <cstdint>

namespace lidarmap::sim {

// The LMS100 datasheet's measuring error: a statistical error (1 sigma 12 mm) per reading and a
// systematic error (within +-30 mm) that is constant for one device, plus the 0.5-20 m range.
struct NoiseModel {
  double sigma = 0.012;             // m, statistical error (1 sigma)
  double systematic_limit = 0.030;  // m, bound of the per-device systematic error
  // When set, the systematic error is this value instead of one drawn from the seed.
  bool fixed_systematic = false;
  double systematic = 0.0;           // m
  double range_min = 0.5;            // m; closer returns read as 0 (no return)
  double range_max = 20.0;           // m; farther or no hit reads as 0 (no return)
  double dropout_probability = 0.0;  // chance that a beam returns nothing

  // A noiseless model (for tests that need exact geometry).
  static NoiseModel none() {
    NoiseModel n;
    n.sigma = 0.0;
    n.systematic_limit = 0.0;
    return n;
  }
};

}  // namespace lidarmap::sim
