#include "detect/circle_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "sim/simulated_scanner.h"

namespace lidarmap::detect {
namespace {

// Points on the circle (cx, cy, r) from angle a0 to a1 (rad), n of them, with Gaussian noise of
// `sigma` (m) along the radius.
std::vector<Eigen::Vector2d> arc(double cx, double cy, double r, double a0, double a1, int n,
                                 double sigma = 0.0, std::mt19937_64* rng = nullptr) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < n; ++i) {
    const double a = a0 + (a1 - a0) * i / (n - 1);
    const double rr = r + (rng ? sigma * gauss(*rng) : 0.0);
    pts.emplace_back(cx + rr * std::cos(a), cy + rr * std::sin(a));
  }
  return pts;
}

TEST(CircleFitTest, ExactPointsGiveTheCircle) {
  const std::vector<Eigen::Vector2d> pts = arc(3.0, 0.5, 0.2, 2.0, 4.0, 9);
  for (const CircleFit& fit : {fitCircleTaubin(pts), fitCircleKasa(pts)}) {
    ASSERT_TRUE(fit.ok);
    EXPECT_NEAR(fit.centre.x(), 3.0, 1e-9);
    EXPECT_NEAR(fit.centre.y(), 0.5, 1e-9);
    EXPECT_NEAR(fit.radius, 0.2, 1e-9);
    EXPECT_NEAR(fit.rms, 0.0, 1e-9);
  }
  // A 40 mm leg, three points on its front: still exact.
  const CircleFit leg = fitCircleTaubin(arc(4.3, 0.0, 0.02, 2.6, 3.6, 3));
  ASSERT_TRUE(leg.ok);
  EXPECT_NEAR(leg.centre.x(), 4.3, 1e-9);
  EXPECT_NEAR(leg.radius, 0.02, 1e-9);
}

TEST(CircleFitTest, DegenerateInputIsNotOk) {
  EXPECT_FALSE(fitCircleTaubin({}).ok);
  EXPECT_FALSE(fitCircleTaubin({{1, 1}, {2, 2}}).ok);
  const std::vector<Eigen::Vector2d> line = {{0, 0}, {1, 1}, {2, 2}, {3, 3}};
  EXPECT_FALSE(fitCircleTaubin(line).ok);
  EXPECT_FALSE(fitCircleKasa(line).ok);
  EXPECT_FALSE(fitCircleTaubin({{1, 1}, {1, 1}, {1, 1}}).ok);
}

TEST(CircleFitTest, NoisyFullArcIsRecovered) {
  std::mt19937_64 rng(11);
  const CircleFit fit = fitCircleTaubin(arc(-1.0, 2.0, 0.5, 0.0, 2.0 * M_PI, 200, 0.005, &rng));
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.centre.x(), -1.0, 0.002);
  EXPECT_NEAR(fit.centre.y(), 2.0, 0.002);
  EXPECT_NEAR(fit.radius, 0.5, 0.002);
  EXPECT_NEAR(fit.rms, 0.005, 0.001);
}

// On a short arc Kåsa's fit shrinks the circle; Taubin's stays close (the reason we use it).
TEST(CircleFitTest, TaubinHasLessBiasThanKasaOnAShortArc) {
  std::mt19937_64 rng(5);
  double taubin = 0.0, kasa = 0.0;
  int n = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const std::vector<Eigen::Vector2d> pts = arc(0.0, 0.0, 1.0, -0.5, 0.5, 30, 0.01, &rng);
    const CircleFit t = fitCircleTaubin(pts), k = fitCircleKasa(pts);
    if (!t.ok || !k.ok) continue;
    taubin += t.radius;
    kasa += k.radius;
    ++n;
  }
  ASSERT_GT(n, 390);
  taubin /= n;
  kasa /= n;
  EXPECT_LT(kasa, 0.99);  // Kåsa: biased low
  EXPECT_LT(std::abs(taubin - 1.0), std::abs(kasa - 1.0));
  EXPECT_NEAR(taubin, 1.0, 0.02);
}

// A 0.15 m-radius pillar 2 m ahead in the simulator: the beams that hit it fit it.
TEST(CircleFitTest, RecoversASimulatedCircle) {
  sim::World world;
  world.addCircle({2.0, 0.3, 0.15});
  sim::SimOptions o;
  o.noise = sim::NoiseModel::none();
  sim::SimulatedScanner exact(world, sim::RobotPath::stationary({}), o);
  const sim::BeamGeometry geometry;
  const LaserScan scan = exact.scan(0, geometry).scan;
  std::vector<Eigen::Vector2d> pts;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (scan.ranges[i] <= 0.0f) continue;
    const double a = geometry.angle_min + static_cast<double>(i) * geometry.angle_increment;
    pts.emplace_back(scan.ranges[i] * std::cos(a), scan.ranges[i] * std::sin(a));
  }
  ASSERT_GE(pts.size(), 10u);
  const CircleFit fit = fitCircleTaubin(pts);
  ASSERT_TRUE(fit.ok);
  // Ranges are floats: micrometres.
  EXPECT_NEAR(fit.centre.x(), 2.0, 1e-4);
  EXPECT_NEAR(fit.centre.y(), 0.3, 1e-4);
  EXPECT_NEAR(fit.radius, 0.15, 1e-4);

  // With the datasheet noise (12 mm σ, systematic error fixed at 0) over 50 scans the mean
  // centre and radius are within a centimetre.
  sim::SimOptions noisy;
  noisy.noise.fixed_systematic = true;
  sim::SimulatedScanner scanner(world, sim::RobotPath::stationary({}), noisy);
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
  for (int k = 0; k < 50; ++k) {
    const LaserScan s = scanner.scan(static_cast<uint64_t>(k), geometry).scan;
    std::vector<Eigen::Vector2d> p;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.ranges[i] <= 0.0f) continue;
      const double a = geometry.angle_min + static_cast<double>(i) * geometry.angle_increment;
      p.emplace_back(s.ranges[i] * std::cos(a), s.ranges[i] * std::sin(a));
    }
    const CircleFit f = fitCircleTaubin(p);
    ASSERT_TRUE(f.ok);
    centre += f.centre / 50.0;
    radius += f.radius / 50.0;
  }
  EXPECT_NEAR(centre.x(), 2.0, 0.01);
  EXPECT_NEAR(centre.y(), 0.3, 0.01);
  EXPECT_NEAR(radius, 0.15, 0.01);
}

}  // namespace
}  // namespace lidarmap::detect
