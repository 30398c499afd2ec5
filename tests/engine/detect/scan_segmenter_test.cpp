#include "detect/scan_segmenter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "engine/detect/detect_test_scans.h"
#include "geometry/pose2d.h"

namespace lidarmap::detect {
namespace {

using testing::kHalfDegree;
using testing::makeScan;
using testing::scanOf;
using testing::wallAhead;

TEST(SegmenterTest, BreakDistanceFollowsBorgesAldon) {
  const ScanSegmenter seg;
  // d_max = r·sin(Δφ)/sin(λ − Δφ) + 3σ_r at 2 m, 0.5°, λ = 10°, σ_r = 12 mm: 141.7 mm.
  const double expected = 2.0 * std::sin(kHalfDegree) / std::sin(M_PI / 18.0 - kHalfDegree) + 0.036;
  EXPECT_NEAR(seg.breakDistance(2.0, kHalfDegree), expected, 1e-12);
  EXPECT_NEAR(seg.breakDistance(2.0, kHalfDegree), 0.14175, 1e-5);
  // Grows with range and with the step.
  EXPECT_GT(seg.breakDistance(8.0, kHalfDegree), seg.breakDistance(2.0, kHalfDegree));
  EXPECT_GT(seg.breakDistance(2.0, kHalfDegree), seg.breakDistance(2.0, 0.5 * kHalfDegree));
  EXPECT_TRUE(std::isinf(seg.breakDistance(2.0, M_PI / 4.0)));  // step above lambda
}

TEST(SegmenterTest, TwoObjectsAtDifferentRangesSplit) {
  // Ten beams on something at 2 m, then ten on something at 3 m: 1 m apart in range.
  std::vector<float> ranges(10, 2.0f);
  ranges.insert(ranges.end(), 10, 3.0f);
  const std::vector<ScanSegment> s = ScanSegmenter().segment(makeScan(ranges));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].first_beam, 0u);
  EXPECT_EQ(s[0].last_beam, 9u);
  EXPECT_EQ(s[1].first_beam, 10u);
  EXPECT_EQ(s[1].last_beam, 19u);
  EXPECT_EQ(s[0].size(), 10u);
  EXPECT_NEAR(s[1].points[0].norm(), 3.0, 1e-6);
  EXPECT_DOUBLE_EQ(s[0].angle_increment, static_cast<float>(kHalfDegree));
}

TEST(SegmenterTest, SmallRangeStepStaysTogether) {
  // 5 cm in range at 2 m is within d_max (14 cm): one object with a step in it.
  std::vector<float> ranges(10, 2.0f);
  ranges.insert(ranges.end(), 10, 2.05f);
  EXPECT_EQ(ScanSegmenter().segment(makeScan(ranges)).size(), 1u);
}

TEST(SegmenterTest, ContinuousWallIsOneSegment) {
  // A wall 3 m ahead seen over ±60° (incidence 30° and steeper), 241 beams.
  const LaserScan scan =
      scanOf(241, -M_PI / 3.0, kHalfDegree, [](double a) { return wallAhead(3.0, a); });
  const std::vector<ScanSegment> s = ScanSegmenter().segment(scan);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].first_beam, 0u);
  EXPECT_EQ(s[0].last_beam, 240u);
  EXPECT_EQ(s[0].size(), 241u);
}

TEST(SegmenterTest, NoReturnBreaksASegment) {
  LaserScan scan =
      scanOf(101, -M_PI / 8.0, kHalfDegree, [](double a) { return wallAhead(3.0, a); });
  scan.ranges[50] = 0.0f;   // no return
  scan.ranges[80] = 25.0f;  // beyond range_max: not valid either
  const std::vector<ScanSegment> s = ScanSegmenter().segment(scan);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].last_beam, 49u);
  EXPECT_EQ(s[1].first_beam, 51u);
  EXPECT_EQ(s[1].last_beam, 79u);
  EXPECT_EQ(s[2].first_beam, 81u);
  EXPECT_EQ(s[2].last_beam, 100u);
}

TEST(SegmenterTest, GrazingWallBreaksUpAsLambdaSays) {
  // A wall along y = 1 m to the left: a beam at angle a meets it at incidence a. Beyond λ = 10°
  // the neighbouring points are closer than d_max and the wall holds together; at 5..8°
  // (7..11.5 m away) they are farther apart and every point is its own segment.
  const auto wall_left = [](double a) { return a > 0.0 ? 1.0 / std::sin(a) : 0.0; };
  const LaserScan steep = scanOf(41, degToRad(20.0), kHalfDegree, wall_left);  // 20..40°
  EXPECT_EQ(ScanSegmenter().segment(steep).size(), 1u);
  const LaserScan grazing = scanOf(7, degToRad(5.0), kHalfDegree, wall_left);  // 5..8°
  EXPECT_EQ(ScanSegmenter().segment(grazing).size(), 7u);
  // A larger lambda accepts it as one surface.
  ScanSegmenterOptions o;
  o.lambda = degToRad(3.0);
  EXPECT_EQ(ScanSegmenter(o).segment(grazing).size(), 1u);
}

TEST(SegmenterTest, SinglePointSegmentsAreKeptAndFlagged) {
  // A far thin leg hit by one beam at 9 m, a wall at 12 m behind it.
  std::vector<float> ranges(10, 12.0f);
  ranges[5] = 9.0f;
  const std::vector<ScanSegment> s = ScanSegmenter().segment(makeScan(ranges));
  ASSERT_EQ(s.size(), 3u);
  EXPECT_FALSE(s[0].singlePoint());
  EXPECT_TRUE(s[1].singlePoint());
  EXPECT_EQ(s[1].first_beam, 5u);
  EXPECT_EQ(s[1].last_beam, 5u);
  EXPECT_FALSE(s[2].singlePoint());

  ScanSegmenterOptions o;
  o.min_points = 2;
  EXPECT_EQ(ScanSegmenter(o).segment(makeScan(ranges)).size(), 2u);
}

TEST(SegmenterTest, EmptyAndAllNoReturnScans) {
  EXPECT_TRUE(ScanSegmenter().segment(makeScan({})).empty());
  EXPECT_TRUE(ScanSegmenter().segment(makeScan(std::vector<float>(50, 0.0f))).empty());
}

TEST(SegmenterTest, OptionsAreValidated) {
  ScanSegmenterOptions o;
  EXPECT_TRUE(ScanSegmenter::validate(o).ok());
  o.lambda = 0.0;
  EXPECT_NE(ScanSegmenter::validate(o).error().find("lambda"), std::string::npos);
  EXPECT_THROW(ScanSegmenter{o}, std::invalid_argument);
  o = {};
  o.sigma_r = -1.0;
  EXPECT_NE(ScanSegmenter::validate(o).error().find("sigma_r"), std::string::npos);
  o = {};
  o.min_points = 0;
  EXPECT_NE(ScanSegmenter::validate(o).error().find("min_points"), std::string::npos);
}

}  // namespace
}  // namespace lidarmap::detect
