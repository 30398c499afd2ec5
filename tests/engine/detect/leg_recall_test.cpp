#include "detect/leg_recall.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "detect/min_detectable_size.h"

namespace lidarmap::detect {
namespace {

// Rows by range (the options' ranges are 1..10 m).
const LegRecallRow& at(const LegRecallResult& r, double range) {
  for (const LegRecallRow& row : r.rows) {
    if (std::abs(row.range - range) < 1e-9) return row;
  }
  throw std::out_of_range("no row for that range");
}

LegRecallOptions options(double step) {
  LegRecallOptions o;
  o.angle_increment = step;
  o.scan_period = step < M_PI / 360.0 - 1e-9 ? 0.04 : 0.02;  // 25 Hz at 0.25°
  o.scans_per_seed = 50;
  o.seeds = {1, 2, 3};  // 150 (scan, leg) pairs per range
  return o;
}

// 40 mm legs at 0.5°: D_min passes 40 mm at 4.58 m. Below that every scan finds the leg; beyond
// it the leg falls between the beams on some scans, about as often as geometry says.
TEST(DetectionRecallTest, TableLegsAtHalfDegree) {
  const LegRecallResult r = measureLegRecall(options(M_PI / 360.0));
  ASSERT_EQ(r.rows.size(), 10u);
  EXPECT_EQ(r.scans, 150);
  for (double range : {1.0, 2.0, 3.0, 4.0}) {
    EXPECT_GT(at(r, range).recall, 0.9) << range << " m";
    EXPECT_LT(at(r, range).mean_error, 0.03) << range << " m";
  }
  EXPECT_LT(at(r, 4.0).min_detectable, 0.040);
  EXPECT_GT(at(r, 5.0).min_detectable, 0.040);
  EXPECT_LT(at(r, 9.0).recall, 0.8);
  EXPECT_LT(at(r, 10.0).recall, 0.8);
  EXPECT_GT(at(r, 9.0).recall, 0.3);  // still seen on a good part of the scans
  // Beyond the resolvable range recall follows the chance that a beam hits (±0.15).
  for (double range : {6.0, 8.0, 10.0}) {
    EXPECT_NEAR(at(r, range).recall, at(r, range).expected_hit_fraction, 0.15) << range << " m";
  }
  // Found legs are well placed at any range: within 5 cm on average.
  for (const LegRecallRow& row : r.rows) EXPECT_LT(row.mean_error, 0.05) << row.range << " m";
  EXPECT_LT(r.spurious_round_per_scan, 0.5);
}

// At 0.25° D_min stays below 40 mm up to 9.17 m: legs are found on nearly every scan out to 9 m.
TEST(DetectionRecallTest, TableLegsAtQuarterDegree) {
  const LegRecallResult r = measureLegRecall(options(M_PI / 720.0));
  ASSERT_EQ(r.rows.size(), 10u);
  for (double range : {1.0, 2.0, 5.0, 8.0, 9.0}) {
    EXPECT_GT(at(r, range).recall, 0.85) << range << " m";
  }
  EXPECT_LT(at(r, 9.0).min_detectable, 0.040);
  EXPECT_GT(at(r, 10.0).min_detectable, 0.040);
  // Better than 0.5° where 0.5° is past its limit.
  const LegRecallResult half = measureLegRecall(options(M_PI / 360.0));
  EXPECT_GT(at(r, 8.0).recall, at(half, 8.0).recall + 0.2);
  for (const LegRecallRow& row : r.rows) EXPECT_LT(row.mean_error, 0.05) << row.range << " m";
}

TEST(DetectionRecallTest, BadRangesAreRejected) {
  LegRecallOptions o;
  o.ranges = {};
  EXPECT_THROW(measureLegRecall(o), std::invalid_argument);
  o.ranges = {25.0};
  EXPECT_THROW(measureLegRecall(o), std::invalid_argument);
}

}  // namespace
}  // namespace lidarmap::detect
