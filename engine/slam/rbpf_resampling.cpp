#include "slam/rbpf_resampling.h"

#include <algorithm>
#include <cmath>

namespace lidarmap::slam {

std::vector<double> normalizeLogWeights(const std::vector<double>& log_weights) {
  std::vector<double> w(log_weights.size());
  if (w.empty()) return w;
  const double lmax = *std::max_element(log_weights.begin(), log_weights.end());
  double sum = 0;
  for (std::size_t i = 0; i < w.size(); ++i) sum += (w[i] = std::exp(log_weights[i] - lmax));
  for (double& x : w) x /= sum;
  return w;
}

double effectiveSampleSize(const std::vector<double>& weights) {
  double s2 = 0;
  for (double x : weights) s2 += x * x;
  return s2 > 0 ? 1.0 / s2 : 0.0;
}

std::vector<int> systematicResample(const std::vector<double>& weights, double u0, int count) {
  std::vector<int> out;
  if (weights.empty() || count <= 0) return out;
  double total = 0;
  for (double x : weights) total += x;
  out.reserve(count);
  const double step = total / count;
  double cumulative = weights[0];
  int i = 0;
  const int n = static_cast<int>(weights.size());
  for (int k = 0; k < count; ++k) {
    // The k-th pointer sits at (u0 + k) * total / count; a pointer on a boundary takes the next
    // particle, so that a zero weight is never drawn.
    const double target = (u0 + k) * step;
    while (cumulative <= target && i + 1 < n) cumulative += weights[++i];
    out.push_back(i);
  }
  return out;
}

}  // namespace lidarmap::slam
