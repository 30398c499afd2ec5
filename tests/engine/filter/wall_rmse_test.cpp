#include "filter/wall_rmse.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "sim/simulated_scanner.h"
#include "testing/test_data.h"

namespace lidarmap::filter {
namespace {

constexpr double kSigma = 0.012;  // m, the simulator's (and the LMS100 datasheet's) 1 sigma

// The LMS100's geometry: 541 beams from -135 deg (device -45 deg) in 0.5 deg steps.
sim::BeamGeometry lms100Geometry() {
  sim::BeamGeometry g;
  g.angle_min = degToRad(-135.0);
  g.angle_increment = degToRad(0.5);
  g.count = 541;
  return g;
}

// `count` scans of the built-in wall (1.000 m ahead) by a standing scanner at the origin.
std::vector<LaserScan> wallScans(const sim::NoiseModel& noise, int count, uint64_t seed = 1) {
  sim::SimOptions o;
  o.noise = noise;
  o.seed = seed;
  sim::SimulatedScanner scanner(sim::World::builtin("wall"), sim::RobotPath::stationary({}), o);
  const sim::BeamGeometry g = lms100Geometry();
  std::vector<LaserScan> scans;
  scans.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) scans.push_back(scanner.scan(static_cast<uint64_t>(k), g).scan);
  return scans;
}

sim::NoiseModel noiseWithSystematic(double systematic) {
  sim::NoiseModel n;  // default: sigma 12 mm
  n.fixed_systematic = true;
  n.systematic = systematic;
  return n;
}

// 2000 scans (40 s at 50 Hz) with the default noise and no systematic error, made once.
const std::vector<LaserScan>& unbiasedScans() {
  static const std::vector<LaserScan> scans = wallScans(noiseWithSystematic(0.0), 2000);
  return scans;
}

TEST(WallRmseTest, ThesisSectorHas83Beams) {
  LaserScan s;
  s.angle_min = static_cast<float>(degToRad(-135.0));
  s.angle_increment = static_cast<float>(degToRad(0.5));
  s.ranges.assign(541, 1.0f);
  EXPECT_EQ(sectorBeamCount(s, WallRmseOptions{}), 83);
  WallRmseOptions narrow;
  narrow.sector_start_deg = 90.0;
  narrow.sector_end_deg = 90.0;
  EXPECT_EQ(sectorBeamCount(s, narrow), 1);  // straight ahead only
  s.angle_increment = static_cast<float>(degToRad(0.25));
  s.ranges.assign(1081, 1.0f);
  EXPECT_EQ(sectorBeamCount(s, WallRmseOptions{}), 165);
}

TEST(WallRmseTest, NoiselessWallHasNoError) {
  const std::vector<LaserScan> scans = wallScans(sim::NoiseModel::none(), 5);
  const WallRmseResult r = computeWallRmse(scans, WallRmseOptions{});
  EXPECT_EQ(r.sector_beams, 83);
  ASSERT_EQ(r.rmse.size(), 5u);
  for (std::size_t k = 0; k < r.rmse.size(); ++k) {
    EXPECT_LT(r.rmse[k], 1e-4);
    EXPECT_EQ(r.beams_used[k], 83);
    EXPECT_EQ(r.beams_missing[k], 0);
    EXPECT_EQ(r.stamps[k], scans[k].stamp);
  }
  EXPECT_EQ(r.summary.scans, 5u);
  EXPECT_LT(r.summary.max, 1e-4);

  // The wrong known distance shows as the offset.
  WallRmseOptions off;
  off.known_distance = 0.99;
  EXPECT_NEAR(computeWallRmse(scans, off).summary.mean, 0.01, 1e-4);
}

// sigma 12 mm, no systematic error: the mean over N scans divides the error by sqrt(N).
TEST(WallRmseTest, MeanFilterReducesTheStatisticalError) {
  const std::vector<LaserScan>& scans = unbiasedScans();
  const RawAndMeanRmse n10 = compareRawAndMean(scans, WallRmseOptions{}, 10);
  EXPECT_EQ(n10.raw.summary.scans, 2000u);
  EXPECT_NEAR(n10.raw.summary.mean, kSigma, 0.1 * kSigma);
  EXPECT_EQ(n10.mean.summary.scans, 200u);
  EXPECT_NEAR(n10.mean.summary.mean, kSigma / std::sqrt(10.0), 0.2 * kSigma / std::sqrt(10.0));

  const RawAndMeanRmse n100 = compareRawAndMean(scans, WallRmseOptions{}, 100);
  EXPECT_EQ(n100.mean.summary.scans, 20u);
  EXPECT_NEAR(n100.mean.summary.mean, kSigma / 10.0, 0.3 * kSigma / 10.0);
  EXPECT_LE(n100.mean.summary.min, n100.mean.summary.mean);
  EXPECT_GE(n100.mean.summary.max, n100.mean.summary.mean);
  EXPECT_GT(n100.mean.summary.std, 0.0);
}

// A systematic error of +20 mm does not average out: it dominates the filtered RMSE.
TEST(WallRmseTest, SystematicErrorSurvivesTheMeanFilter) {
  const RawAndMeanRmse r =
      compareRawAndMean(wallScans(noiseWithSystematic(0.020), 2000), WallRmseOptions{}, 100);
  EXPECT_NEAR(r.raw.summary.mean, std::hypot(0.020, kSigma), 0.002);
  EXPECT_GT(r.mean.summary.mean, 0.018);
  EXPECT_LT(r.mean.summary.mean, 0.022);
}

TEST(WallRmseTest, MissingBeamsAreExcludedAndCounted) {
  std::vector<LaserScan> scans = wallScans(sim::NoiseModel::none(), 2);
  // Four sector beams (device 88..89.5 deg) without a return in scan 0, the whole sector in 1.
  for (std::size_t i = 266; i < 270; ++i) scans[0].ranges[i] = 0.0f;
  scans[0].ranges[300] = 1.5f;  // a wrong reading: 1.5 cos(15 deg) = 1.449 m
  for (std::size_t i = 0; i < scans[1].size(); ++i) scans[1].ranges[i] = 0.0f;
  const WallRmseResult r = computeWallRmse(scans, WallRmseOptions{});
  EXPECT_EQ(r.beams_used[0], 79);
  EXPECT_EQ(r.beams_missing[0], 4);
  EXPECT_NEAR(r.rmse[0], (1.5 * std::cos(degToRad(15.0)) - 1.0) / std::sqrt(79.0), 1e-5);
  EXPECT_EQ(r.beams_used[1], 0);
  EXPECT_EQ(r.beams_missing[1], 83);
  EXPECT_TRUE(std::isnan(r.rmse[1]));
  EXPECT_EQ(r.summary.scans, 1u);  // the scan without an RMSE is left out
  EXPECT_DOUBLE_EQ(r.summary.mean, r.rmse[0]);
  EXPECT_EQ(r.summary.std, 0.0);
}

TEST(WallRmseTest, WritesTheSeriesAsCsv) {
  WallRmseResult r;
  r.rmse = {0.0121234, std::nan(""), 0.0089};
  r.beams_used = {83, 0, 80};
  r.beams_missing = {0, 83, 3};
  r.stamps = {1134864629.895182, 0.02, 0.04};
  const std::string expected =
      "scan_index,stamp,rmse_m,beams\n"
      "0,1134864629.895182,0.012123,83\n"
      "1,0.020000,,0\n"
      "2,0.040000,0.008900,80\n";
  EXPECT_EQ(wallRmseCsv(r), expected);

  const std::string path = ::testing::TempDir() + "wall_rmse_test.csv";
  ASSERT_TRUE(writeWallRmseCsv(r, path).ok());
  EXPECT_EQ(testing::readFile(path), expected);
  std::remove(path.c_str());

  const Status bad = writeWallRmseCsv(r, "/nonexistent/dir/rmse.csv");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("cannot write '/nonexistent/dir/rmse.csv'"), std::string::npos);
}

TEST(WallRmseTest, CompareWithoutFilterAndBadCounts) {
  const std::vector<LaserScan> scans(unbiasedScans().begin(), unbiasedScans().begin() + 50);
  const RawAndMeanRmse one = compareRawAndMean(scans, WallRmseOptions{}, 1);
  EXPECT_EQ(one.mean.rmse, one.raw.rmse);
  const RawAndMeanRmse sliding =
      compareRawAndMean(scans, WallRmseOptions{}, 10, MeanFilterOptions::kSliding);
  EXPECT_EQ(sliding.mean.rmse.size(), 50u);
  EXPECT_DOUBLE_EQ(sliding.mean.rmse[0], sliding.raw.rmse[0]);  // a window of one scan
  EXPECT_THROW(compareRawAndMean(scans, WallRmseOptions{}, 0), std::invalid_argument);
  EXPECT_THROW(compareRawAndMean(scans, WallRmseOptions{}, 101), std::invalid_argument);

  EXPECT_TRUE(validateWallRmseOptions(WallRmseOptions{}).ok());
  WallRmseOptions o;
  o.known_distance = 0.0;
  EXPECT_FALSE(validateWallRmseOptions(o).ok());
  o.known_distance = 1.0;
  o.sector_start_deg = 120.0;
  EXPECT_FALSE(validateWallRmseOptions(o).ok());
}

}  // namespace
}  // namespace lidarmap::filter
