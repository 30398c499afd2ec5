#include "slam/rbpf_resampling.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lidarmap::slam {
namespace {

std::vector<int> counts(const std::vector<int>& idx, int n) {
  std::vector<int> c(n, 0);
  for (int i : idx) ++c[i];
  return c;
}

TEST(RbpfResampling, EffectiveSampleSizeOfHandMadeWeights) {
  EXPECT_DOUBLE_EQ(effectiveSampleSize(std::vector<double>(30, 1.0 / 30)), 30.0);
  std::vector<double> w(30, 1e-6);
  w[7] = 1.0 - 29e-6;
  EXPECT_NEAR(effectiveSampleSize(w), 1.0, 1e-3);
  // Two equal halves: N_eff = 2.
  EXPECT_DOUBLE_EQ(effectiveSampleSize({0.5, 0.5, 0.0, 0.0}), 2.0);
}

TEST(RbpfResampling, NormalisesLogWeightsOfAnyMagnitude) {
  const auto w = normalizeLogWeights({-10000.0, -10000.0 + std::log(3.0)});
  EXPECT_NEAR(w[0], 0.25, 1e-12);
  EXPECT_NEAR(w[1], 0.75, 1e-12);
  const auto e = normalizeLogWeights({5.0, 5.0, 5.0});
  EXPECT_NEAR(effectiveSampleSize(e), 3.0, 1e-12);
}

TEST(RbpfResampling, SystematicResamplingCounts) {
  // Equal weights: each particle once, whatever the offset.
  for (double u0 : {0.05, 0.3, 0.999}) {
    EXPECT_EQ(counts(systematicResample(std::vector<double>(10, 0.1), u0, 10), 10),
              std::vector<int>(10, 1));
  }
  // One dominant particle takes all.
  std::vector<double> w(10, 0.0);
  w[4] = 1.0;
  EXPECT_EQ(counts(systematicResample(w, 0.5, 10), 10)[4], 10);
  // Weights 0.5, 0.3, 0.2 over 10 draws: exactly 5, 3, 2 copies (floor or ceil of N w).
  const auto c = counts(systematicResample({0.5, 0.3, 0.2}, 0.5, 10), 3);
  EXPECT_EQ(c, (std::vector<int>{5, 3, 2}));
  // Unnormalised 0.45, 0.35, 0.2 over 10 (x2): copies within floor/ceil of 10 w, sorted indices.
  for (double u0 : {0.01, 0.5, 0.99}) {
    const auto idx = systematicResample({0.9, 0.7, 0.4}, u0, 10);
    ASSERT_EQ(idx.size(), 10u);
    EXPECT_TRUE(std::is_sorted(idx.begin(), idx.end()));
    const auto k = counts(idx, 3);
    EXPECT_TRUE(k[0] == 4 || k[0] == 5) << k[0];
    EXPECT_TRUE(k[1] == 3 || k[1] == 4) << k[1];
    EXPECT_EQ(k[2], 2);
  }
}

}  // namespace
}  // namespace lidarmap::slam
