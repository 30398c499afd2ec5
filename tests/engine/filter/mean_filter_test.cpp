#include "filter/mean_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace lidarmap::filter {
namespace {

LaserScan makeScan(std::vector<float> ranges, double stamp = 0.0, float angle_min = -1.0f) {
  LaserScan s;
  s.stamp = stamp;
  s.scan_counter = static_cast<uint32_t>(stamp);
  s.angle_min = angle_min;
  s.angle_increment = 0.01f;
  s.scan_time = 0.02f;
  s.range_min = 0.5f;
  s.range_max = 20.0f;
  s.ranges = std::move(ranges);
  return s;
}

MeanFilterOptions options(int scans, MeanFilterOptions::Mode mode) {
  MeanFilterOptions o;
  o.scans = scans;
  o.mode = mode;
  return o;
}

TEST(MeanFilterTest, NoReturnsAreLeftOutOfTheMean) {
  MeanFilter f(options(3, MeanFilterOptions::kDevice));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Beam 0: three returns. Beam 1: one return among zeros. Beam 2: a NaN and a reading beyond
  // range_max, both invalid. Beam 3: never a return. Beam 4: below range_min.
  EXPECT_FALSE(f.add(makeScan({1.0f, 0.0f, 2.0f, 0.0f, 0.3f}, 1)).has_value());
  EXPECT_FALSE(f.add(makeScan({3.0f, 0.0f, nan, 0.0f, 0.4f}, 2)).has_value());
  const std::optional<LaserScan> m = f.add(makeScan({2.0f, 5.0f, 25.0f, 0.0f, 1.0f}, 3));
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->ranges, (std::vector<float>{2.0f, 5.0f, 2.0f, 0.0f, 1.0f}));
  EXPECT_TRUE(m->intensities.empty());
}

TEST(MeanFilterTest, DeviceModeEmitsOneScanPerBatch) {
  MeanFilter f(options(4, MeanFilterOptions::kDevice));
  std::vector<std::size_t> emitted_at;
  for (std::size_t k = 0; k < 13; ++k) {
    const float v = 1.0f + 0.5f * static_cast<float>(k);
    LaserScan s = makeScan({v, 2.0f * v}, static_cast<double>(k));
    s.intensities = {10.0f * v, 100.0f};
    const std::optional<LaserScan> m = f.add(s);
    EXPECT_EQ(f.windowSize(), static_cast<int>((k + 1) % 4));
    if (!m) continue;
    emitted_at.push_back(k);
    // The mean of inputs k-3..k: 1 + 0.5 (k - 1.5).
    const float mean = 1.0f + 0.5f * (static_cast<float>(k) - 1.5f);
    EXPECT_FLOAT_EQ(m->ranges[0], mean);
    EXPECT_FLOAT_EQ(m->ranges[1], 2.0f * mean);
    EXPECT_FLOAT_EQ(m->intensities[0], 10.0f * mean);
    EXPECT_FLOAT_EQ(m->intensities[1], 100.0f);
    EXPECT_EQ(m->stamp, static_cast<double>(k));  // the newest scan's
    EXPECT_EQ(m->scan_counter, k);
    EXPECT_FLOAT_EQ(m->scan_time, 4 * 0.02f);
    EXPECT_EQ(m->angle_min, -1.0f);
    EXPECT_EQ(m->angle_increment, 0.01f);
  }
  EXPECT_EQ(emitted_at, (std::vector<std::size_t>{3, 7, 11}));
}

// The running sums against a brute-force mean over the window, on random scans with no returns.
TEST(MeanFilterTest, SlidingModeMatchesBruteForce) {
  constexpr int kWindow = 7;
  constexpr std::size_t kBeams = 60;
  MeanFilter f(options(kWindow, MeanFilterOptions::kSliding));
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> range(0.5f, 20.0f);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<LaserScan> seen;
  for (int k = 0; k < 300; ++k) {
    std::vector<float> r(kBeams);
    for (float& v : r) v = unit(rng) < 0.3f ? 0.0f : range(rng);
    r[5] = 0.0f;  // a beam that never returns
    LaserScan s = makeScan(r, k);
    s.intensities.resize(kBeams);
    for (float& v : s.intensities) v = std::round(255.0f * unit(rng));
    seen.push_back(s);
    const std::optional<LaserScan> m = f.add(s);
    ASSERT_TRUE(m.has_value());  // one output per input, from the first
    EXPECT_EQ(m->stamp, static_cast<double>(k));
    EXPECT_EQ(f.windowSize(), std::min(k + 1, kWindow));

    const std::size_t first = seen.size() > kWindow ? seen.size() - kWindow : 0;
    for (std::size_t i = 0; i < kBeams; ++i) {
      double sum = 0.0, isum = 0.0;
      int n = 0;
      for (std::size_t j = first; j < seen.size(); ++j) {
        if (seen[j].ranges[i] == 0.0f) continue;
        sum += seen[j].ranges[i];
        isum += seen[j].intensities[i];
        ++n;
      }
      const float expected = n > 0 ? static_cast<float>(sum / n) : 0.0f;
      const float expected_i = n > 0 ? static_cast<float>(isum / n) : 0.0f;
      // The sums are exact, so the running mean equals the brute-force one to the bit.
      ASSERT_EQ(m->ranges[i], expected) << "scan " << k << " beam " << i;
      ASSERT_EQ(m->intensities[i], expected_i) << "scan " << k << " beam " << i;
    }
  }
}

TEST(MeanFilterTest, GeometryChangeStartsANewWindow) {
  MeanFilter device(options(3, MeanFilterOptions::kDevice));
  EXPECT_FALSE(device.add(makeScan({1.0f, 1.0f}, 1)));
  EXPECT_FALSE(device.add(makeScan({1.0f, 1.0f}, 2)));
  // Another angle_min: the two buffered scans are dropped.
  EXPECT_FALSE(device.add(makeScan({5.0f, 6.0f}, 3, -2.0f)));
  EXPECT_EQ(device.windowSize(), 1);
  EXPECT_FALSE(device.add(makeScan({5.0f, 6.0f}, 4, -2.0f)));
  const std::optional<LaserScan> m = device.add(makeScan({5.0f, 6.0f}, 5, -2.0f));
  ASSERT_TRUE(m);
  EXPECT_EQ(m->ranges, (std::vector<float>{5.0f, 6.0f}));
  EXPECT_EQ(m->angle_min, -2.0f);

  MeanFilter sliding(options(5, MeanFilterOptions::kSliding));
  sliding.add(makeScan({1.0f, 1.0f}, 1));
  sliding.add(makeScan({1.0f, 1.0f}, 2));
  // Another beam count.
  const std::optional<LaserScan> s = sliding.add(makeScan({3.0f, 3.0f, 3.0f}, 3));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->ranges, (std::vector<float>{3.0f, 3.0f, 3.0f}));
  EXPECT_EQ(sliding.windowSize(), 1);
  // Another increment.
  LaserScan finer = makeScan({4.0f, 4.0f, 4.0f}, 4);
  finer.angle_increment = 0.005f;
  EXPECT_EQ(sliding.add(finer)->ranges, (std::vector<float>{4.0f, 4.0f, 4.0f}));
  EXPECT_EQ(sliding.windowSize(), 1);
}

TEST(MeanFilterTest, IntensitiesNeedEveryScanOfTheWindow) {
  MeanFilter f(options(2, MeanFilterOptions::kSliding));
  LaserScan a = makeScan({1.0f}, 1);
  a.intensities = {100.0f};
  LaserScan b = makeScan({3.0f}, 2);  // no intensities
  EXPECT_EQ(f.add(a)->intensities, std::vector<float>{100.0f});
  EXPECT_TRUE(f.add(b)->intensities.empty());
  EXPECT_TRUE(f.add(a)->intensities.empty());   // b is still in the window
  const std::optional<LaserScan> m = f.add(a);  // b has left
  EXPECT_EQ(m->intensities, std::vector<float>{100.0f});
  EXPECT_EQ(m->ranges, std::vector<float>{1.0f});
}

TEST(MeanFilterTest, ResetForgetsTheWindow) {
  MeanFilter f(options(2, MeanFilterOptions::kDevice));
  f.add(makeScan({1.0f}, 1));
  f.reset();
  EXPECT_EQ(f.windowSize(), 0);
  EXPECT_FALSE(f.add(makeScan({3.0f}, 2)));
  EXPECT_EQ(f.add(makeScan({5.0f}, 3))->ranges, std::vector<float>{4.0f});
}

TEST(MeanFilterTest, RejectsBadOptions) {
  EXPECT_TRUE(MeanFilter::validate(MeanFilterOptions{}).ok());
  EXPECT_TRUE(MeanFilter::validate(options(2, MeanFilterOptions::kSliding)).ok());
  EXPECT_TRUE(MeanFilter::validate(options(100, MeanFilterOptions::kDevice)).ok());
  const Status one = MeanFilter::validate(options(1, MeanFilterOptions::kDevice));
  ASSERT_FALSE(one.ok());
  EXPECT_EQ(one.error(), "mean filter: scans must be in 2..100, got 1");
  EXPECT_FALSE(MeanFilter::validate(options(101, MeanFilterOptions::kDevice)).ok());
  EXPECT_THROW(MeanFilter(options(0, MeanFilterOptions::kDevice)), std::invalid_argument);
  EXPECT_THROW(MeanFilter(options(1000, MeanFilterOptions::kSliding)), std::invalid_argument);
}

}  // namespace
}  // namespace lidarmap::filter
