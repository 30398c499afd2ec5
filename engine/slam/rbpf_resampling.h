#pragma once

#include <vector>

namespace lidarmap::slam {

// Weight handling of the particle filter (Grisetti, Stachniss, Burgard, "Improved techniques for
// grid mapping with Rao-Blackwellized particle filters", IEEE T-RO 2007, sections IV-V).

// Normalised weights (summing to 1) from log-weights; stable for log-weights of any magnitude.
std::vector<double> normalizeLogWeights(const std::vector<double>& log_weights);
// N_eff = 1 / sum(w_i^2) of normalised weights: N for equal weights, 1 for one dominant particle.
double effectiveSampleSize(const std::vector<double>& weights);
// Systematic (low-variance) resampling: `count` indices drawn with one offset u0 in [0, 1): index
// i appears floor or ceil of count * w_i times. Weights need not be normalised.
std::vector<int> systematicResample(const std::vector<double>& weights, double u0, int count);

}  // namespace lidarmap::slam
