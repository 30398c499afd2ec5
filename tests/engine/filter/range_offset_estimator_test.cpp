#include "filter/range_offset_estimator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "session/scan_filter_stage.h"
#include "sim/robot_path.h"
#include "sim/simulated_scanner.h"
#include "sim/world.h"

namespace lidarmap::filter {
namespace {

// The LMS100's datasheet noise (sigma 12 mm) and a systematic error fixed to `offset`.
sim::SimOptions deviceWithOffset(double offset, uint64_t seed = 3) {
  sim::SimOptions o;
  o.seed = seed;
  o.noise.fixed_systematic = true;
  o.noise.systematic = offset;
  return o;
}

// A 7 m x 5 m room, the scanner standing off its centre and turned, so that no wall is seen
// symmetrically.
sim::World room() {
  sim::World w;
  w.addRectangle(-3.0, -2.0, 7.0, 5.0);
  return w;
}

double estimateIn(const sim::World& world, double offset, int scans, RangeOffsetEstimator* est,
                  uint64_t seed = 3) {
  sim::SimulatedScanner sim(world, sim::RobotPath::stationary({0.4, -0.3, 0.35}),
                            deviceWithOffset(offset, seed));
  const sim::BeamGeometry g;
  for (int k = 0; k < scans; ++k) est->add(sim.scan(static_cast<uint64_t>(k), g).scan);
  return est->offset();
}

TEST(RangeOffsetEstimator, FindsTheDevicesSystematicErrorFromStraightWalls) {
  for (double offset : {-0.025, -0.0162, 0.0, 0.012, 0.03}) {
    RangeOffsetEstimator est;
    const double b = estimateIn(room(), offset, 300, &est);
    EXPECT_TRUE(est.ready()) << offset;
    EXPECT_GT(est.stretches(), 100u) << offset;
    EXPECT_NEAR(b, offset, 0.0015) << offset;
    // The standard deviation it reports is honest: the error is within a few of them.
    EXPECT_LT(std::abs(b - offset), 5.0 * est.stddev() + 0.0005) << offset;
  }
}

TEST(RangeOffsetEstimator, OneScanIsNotEnoughButItsEstimateIsNearAlready) {
  RangeOffsetEstimator est;
  const double b = estimateIn(room(), -0.02, 1, &est);
  EXPECT_FALSE(est.ready());
  EXPECT_GT(est.stretches(), 0u);
  EXPECT_NEAR(b, -0.02, 0.015);
  EXPECT_GT(est.stddev(), 0.002);
}

TEST(RangeOffsetEstimator, RoundObstaclesAndEmptyScansAreNotWalls) {
  // Pillars of 0.3-1 m radius only: no straight stretch, nothing learnt.
  sim::World pillars;
  pillars.addCircle({2.5, 0.0, 1.0});
  pillars.addCircle({-2.0, 1.5, 0.6});
  pillars.addCircle({0.0, -3.0, 0.8});
  RangeOffsetEstimator est;
  const double b = estimateIn(pillars, -0.02, 50, &est);
  EXPECT_FALSE(est.ready());
  EXPECT_LT(std::abs(b), 0.01);
  // Nothing in range: no stretch, offset 0.
  RangeOffsetEstimator none;
  EXPECT_EQ(estimateIn(sim::World(), -0.02, 5, &none), 0.0);
  EXPECT_EQ(none.stretches(), 0u);
  EXPECT_TRUE(std::isinf(none.stddev()));
}

// Beyond the datasheet's bound the scans do not fit the model (a real LMS1xx close to its walls
// reads as -48 mm): the estimate is kept but not applied.
TEST(RangeOffsetEstimator, AnEstimateBeyondTheDatasheetsBoundIsNotApplied) {
  RangeOffsetEstimator est;
  const double b = estimateIn(room(), -0.05, 100, &est);
  EXPECT_NEAR(b, -0.05, 0.003);
  EXPECT_TRUE(est.confident());
  EXPECT_FALSE(est.plausible());
  EXPECT_FALSE(est.ready());

  session::ScanFilterStage stage;
  sim::SimulatedScanner device(room(), sim::RobotPath::stationary({0.4, -0.3, 0.35}),
                               deviceWithOffset(-0.05));
  const sim::BeamGeometry g;
  LaserScan last, out;
  for (int k = 0; k < 100; ++k) {
    last = device.scan(static_cast<uint64_t>(k), g).scan;
    out = *stage.process(last);
  }
  EXPECT_TRUE(stage.stats().offset_implausible);
  EXPECT_NEAR(stage.stats().offset_estimate, -0.05, 0.003);
  EXPECT_EQ(stage.stats().range_offset, 0.0);
  EXPECT_EQ(out.ranges, last.ranges);
}

TEST(RangeOffsetEstimator, ValidatesItsOptions) {
  EXPECT_TRUE(RangeOffsetEstimator::validate({}));
  RangeOffsetEstimatorOptions o;
  o.min_points = 3;
  EXPECT_FALSE(RangeOffsetEstimator::validate(o));
  o = {};
  o.max_incidence = 2.0;
  EXPECT_FALSE(RangeOffsetEstimator::validate(o));
  o = {};
  o.limit = 0.0;
  EXPECT_FALSE(RangeOffsetEstimator::validate(o));
  o = {};
  o.max_offset = 0.2;  // beyond limit
  EXPECT_FALSE(RangeOffsetEstimator::validate(o));
}

// The scan filter stage subtracts the estimate once it is ready: the readings it passes on have
// no systematic error left.
TEST(ScanFilterStageRangeOffset, PassesOnReadingsWithoutTheSystematicError) {
  session::ScanFilterOptions options;  // estimates the offset by default
  ASSERT_TRUE(options.estimate_range_offset);
  session::ScanFilterStage stage(options);
  sim::SimulatedScanner device(room(), sim::RobotPath::stationary({0.4, -0.3, 0.35}),
                               deviceWithOffset(-0.0162));
  sim::SimOptions clean_options = deviceWithOffset(0.0);
  clean_options.noise = sim::NoiseModel::none();
  sim::SimulatedScanner truth(room(), sim::RobotPath::stationary({0.4, -0.3, 0.35}),
                              clean_options);
  const sim::BeamGeometry g;
  double sum = 0.0;
  int n = 0;
  for (int k = 0; k < 200; ++k) {
    std::optional<LaserScan> out = stage.process(device.scan(static_cast<uint64_t>(k), g).scan);
    ASSERT_TRUE(out);
    if (k < 100) continue;
    const LaserScan t = truth.scan(static_cast<uint64_t>(k), g).scan;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (!t.valid(i) || !out->valid(i)) continue;
      sum += out->ranges[i] - t.ranges[i];
      ++n;
    }
  }
  ASSERT_GT(n, 10000);
  EXPECT_NEAR(stage.stats().range_offset, -0.0162, 0.0015);
  EXPECT_GT(stage.stats().range_offset_std, 0.0);
  EXPECT_NEAR(sum / n, 0.0, 0.0015);  // was -16.2 mm

  // A fixed offset (e.g. from the wall RMSE test) is subtracted as it is.
  session::ScanFilterOptions fixed;
  fixed.estimate_range_offset = false;
  fixed.range_offset = 0.01;
  session::ScanFilterStage fixed_stage(fixed);
  LaserScan s = truth.scan(0, g).scan;
  const LaserScan before = s;
  const std::optional<LaserScan> out = fixed_stage.process(s);
  ASSERT_TRUE(out);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (before.ranges[i] == 0.0f) EXPECT_EQ(out->ranges[i], 0.0f);
    else EXPECT_NEAR(out->ranges[i], before.ranges[i] - 0.01f, 1e-6);
  }
  fixed.range_offset = 0.8;
  EXPECT_FALSE(session::validate(fixed));
}

}  // namespace
}  // namespace lidarmap::filter
