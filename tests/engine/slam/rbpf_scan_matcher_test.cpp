#include "slam/rbpf_scan_matcher.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/simulated_scanner.h"

namespace lidarmap::slam {
namespace {

// A reference bilinear interpolation built from probability(i, j), cell by cell.
double referenceInterpolate(const TiledGrid& g, double wx, double wy, double* dx, double* dy) {
  const double x = wx / g.resolution() - 0.5, y = wy / g.resolution() - 0.5;
  const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
  const double fx = x - i, fy = y - j;
  const double p00 = g.probability(i, j), p10 = g.probability(i + 1, j);
  const double p01 = g.probability(i, j + 1), p11 = g.probability(i + 1, j + 1);
  *dx = ((1 - fy) * (p10 - p00) + fy * (p11 - p01)) / g.resolution();
  *dy = ((1 - fx) * (p01 - p00) + fx * (p11 - p10)) / g.resolution();
  return (1 - fy) * ((1 - fx) * p00 + fx * p10) + fy * ((1 - fx) * p01 + fx * p11);
}

TEST(TiledGridInterpolation, MatchesCellProbabilitiesInsideAndAcrossTiles) {
  TiledGrid g(0.05);
  // Cells around the tile corner at (0, 0) and inside the tile, with distinct values.
  for (int j = -3; j <= 3; ++j) {
    for (int i = -3; i <= 3; ++i) g.setLogOdds(i, j, 0.3f * i - 0.7f * j + 0.1f * i * j);
  }
  g.setLogOdds(20, 20, 3.0f);
  for (double wx : {-0.12, -0.031, -0.0001, 0.0, 0.024, 0.026, 0.07, 1.0, 1.02, 1.04}) {
    for (double wy : {-0.11, -0.02, 0.0, 0.01, 0.06, 1.01, 1.03}) {
      double dx, dy, rdx, rdy;
      const double v = g.interpolate(wx, wy, &dx, &dy);
      const double r = referenceInterpolate(g, wx, wy, &rdx, &rdy);
      EXPECT_NEAR(v, r, 2e-3) << wx << " " << wy;
      EXPECT_NEAR(dx, rdx, 0.1) << wx << " " << wy;
      EXPECT_NEAR(dy, rdy, 0.1) << wx << " " << wy;
    }
  }
  // The occupied cell (20, 20): its centre holds its probability, the gradient points to it.
  double dx, dy;
  EXPECT_NEAR(g.interpolate(20.5 * 0.05, 20.5 * 0.05, &dx, &dy), g.probability(20, 20), 2e-3);
  g.interpolate(20.1 * 0.05, 20.3 * 0.05, &dx, &dy);
  EXPECT_GT(dx, 0.0);
  EXPECT_GT(dy, 0.0);
  // Unknown space: 0.5 and flat.
  EXPECT_DOUBLE_EQ(g.interpolate(50.0, -30.0, &dx, &dy), 0.5);
  EXPECT_EQ(dx, 0.0);
  EXPECT_EQ(dy, 0.0);
}

TEST(TiledGridInterpolation, CoarseLevelsMaxPoolTheirBlocks) {
  TiledGrid g(0.05);
  g.setLogOdds(5, 9, -1.0f);  // free and unknown: the block (2, 4) of level 1 stays unknown
  g.setLogOdds(6, 8, 2.0f);   // one occupied cell makes its block (3, 4) occupied
  g.setLogOdds(7, 9, -1.0f);
  // The centre of coarse cell (3, 4) at level 1 (0.1 m cells): x = 0.35, y = 0.45.
  EXPECT_NEAR(g.interpolate(0.35, 0.45, nullptr, nullptr, 1), g.probability(6, 8), 2e-3);
  EXPECT_NEAR(g.interpolate(0.25, 0.45, nullptr, nullptr, 1), 0.5, 1e-9);
  // At level 2 (0.2 m cells) the block (1, 2) holds all three; its centre is (0.3, 0.5).
  double dx, dy;
  EXPECT_NEAR(g.interpolate(0.3, 0.5, &dx, &dy, 2), g.probability(6, 8), 2e-3);
  // Half way to the unknown neighbour on the left, the slope is towards the block.
  g.interpolate(0.2, 0.5, &dx, &dy, 2);
  EXPECT_GT(dx, 0.0);
}

// A map of the lab from one scan at the truth; another noisy scan from the same place.
struct LabFixture {
  LabFixture() : sc(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab")) {
    const auto s0 = sc.scan(0, g);
    for (int k = 0; k < 3; ++k) map.update(s0.scan, s0.truth, s0.scan.range_min, 19.9);
    s1 = sc.scan(1, g);
  }
  sim::SimulatedScanner sc;
  sim::BeamGeometry g;
  TiledGrid map{0.05};
  sim::SimulatedScan s1;
};

TEST(RbpfScanMatcher, GaussNewtonRecoversAKnownOffsetOnATiledGrid) {
  LabFixture f;
  const RbpfOptions o;
  const RbpfScanMatcher m(o);
  const RbpfBeams beams = m.prepare(f.s1.scan, f.s1.scan.range_max - 0.01);
  ASSERT_GT(beams.size(), 300u);
  std::size_t with_normal = 0;
  for (std::size_t k = 0; k < beams.size(); ++k) {
    if (beams.nx[k] != 0.0 || beams.ny[k] != 0.0) {
      ++with_normal;
      EXPECT_NEAR(std::hypot(beams.nx[k], beams.ny[k]), 1.0, 1e-9);
    }
  }
  EXPECT_GT(with_normal, beams.size() / 2);  // the lab is mostly walls
  const Pose2D truth = f.s1.truth;
  for (const Pose2D& off : {Pose2D{0.06, -0.05, degToRad(2.0)}, Pose2D{-0.08, 0.03, -degToRad(3.0)},
                            Pose2D{0.02, 0.07, 0.0}}) {
    const Pose2D start{truth.x + off.x, truth.y + off.y, truth.theta + off.theta};
    // A weak prior at the start: the map, not the prior, must decide.
    const Pose2D p = m.gaussNewton(f.map, beams, start, start, 1.0, 1.0, 2);
    EXPECT_LT(std::hypot(p.x - truth.x, p.y - truth.y), 0.01)
        << off.x << " " << off.y << " " << off.theta;
    EXPECT_LT(std::abs(normalizeAngle(p.theta - truth.theta)), degToRad(0.3));
    EXPECT_GT(m.smoothScore(f.map, beams, p), m.smoothScore(f.map, beams, start));
  }
  // A strong prior holds the pose near it.
  const Pose2D start{truth.x + 0.05, truth.y, truth.theta};
  const Pose2D held = m.gaussNewton(f.map, beams, start, start, 1e7, 1e7, 2);
  EXPECT_NEAR(held.x, start.x, 2e-3);
}

TEST(RbpfScanMatcher, GaussNewtonOnAnEmptyMapStaysAtThePrior) {
  const RbpfOptions o;
  const RbpfScanMatcher m(o);
  sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"));
  const auto s = sc.scan(0, sim::BeamGeometry{});
  const RbpfBeams beams = m.prepare(s.scan, s.scan.range_max - 0.01);
  const TiledGrid empty(0.05);
  const Pose2D prior{1.0, 2.0, 0.3};
  const Pose2D p = m.gaussNewton(empty, beams, Pose2D{1.02, 2.0, 0.3}, prior, 10.0, 10.0, 2);
  EXPECT_NEAR(p.x, prior.x, 1e-6);
  EXPECT_NEAR(p.y, prior.y, 1e-6);
  const Pose2D q = m.gaussNewton(empty, beams, prior, prior, 0.0, 0.0, 2);  // no information
  EXPECT_TRUE(std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.theta));
}

}  // namespace
}  // namespace lidarmap::slam
