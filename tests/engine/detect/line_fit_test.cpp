#include "detect/line_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/simulated_scanner.h"

namespace lidarmap::detect {
namespace {

TEST(LineFitTest, ExactPointsOnASlantedLine) {
  // y = 0.5·x + 1 from x = 0 to 4, any orientation of the points' order.
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i <= 8; ++i) pts.emplace_back(0.5 * i, 0.25 * i + 1.0);
  const LineFit fit = fitLine(pts);
  ASSERT_TRUE(fit.ok);
  const Eigen::Vector2d dir = Eigen::Vector2d(2.0, 1.0).normalized();
  EXPECT_NEAR(fit.direction.dot(dir), 1.0, 1e-12);  // from the first point to the last
  EXPECT_NEAR(fit.normal.dot(dir), 0.0, 1e-12);
  EXPECT_NEAR(fit.rms, 0.0, 1e-12);
  EXPECT_NEAR(fit.max_residual, 0.0, 1e-12);
  EXPECT_NEAR(fit.length, std::hypot(4.0, 2.0), 1e-12);
  EXPECT_NEAR(fit.point.x(), 2.0, 1e-12);
  EXPECT_NEAR(fit.point.y(), 2.0, 1e-12);
}

TEST(LineFitTest, VerticalLineAndResiduals) {
  // x = 1 with pairs of points 1 cm either side: rms and max residual 1 cm.
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 10; ++i) {
    pts.emplace_back(0.99, -1.0 + 0.2 * i);
    pts.emplace_back(1.01, -1.0 + 0.2 * i);
  }
  const LineFit fit = fitLine(pts);
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.direction.y(), 1.0, 1e-12);  // from the first point to the last: +y
  EXPECT_NEAR(fit.point.x(), 1.0, 1e-12);
  EXPECT_NEAR(fit.rms, 0.01, 1e-12);
  EXPECT_NEAR(fit.max_residual, 0.01, 1e-12);
}

TEST(LineFitTest, DegenerateInputIsNotOk) {
  EXPECT_FALSE(fitLine({}).ok);
  EXPECT_FALSE(fitLine({{1, 2}}).ok);
  EXPECT_FALSE(fitLine({{1, 2}, {1, 2}}).ok);
  EXPECT_TRUE(fitLine({{1, 2}, {2, 2}}).ok);
}

// The simulator's "wall" world: a flat wall 1 m ahead. The fit finds it at 1 m, facing the
// scanner, with the datasheet's 12 mm range noise as its residual.
TEST(LineFitTest, RecoversASimulatedWall) {
  sim::SimOptions o;
  o.noise.fixed_systematic = true;  // systematic error 0: the wall is where the world says
  sim::SimulatedScanner scanner(sim::World::builtin("wall"), sim::RobotPath::stationary({}), o);
  const sim::BeamGeometry g;
  const LaserScan scan = scanner.scan(3, g).scan;
  std::vector<Eigen::Vector2d> pts;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double a = g.angle_min + static_cast<double>(i) * g.angle_increment;
    if (scan.ranges[i] <= 0.0f || std::abs(a) > M_PI / 4.0) continue;  // within ±45°
    pts.emplace_back(scan.ranges[i] * std::cos(a), scan.ranges[i] * std::sin(a));
  }
  ASSERT_EQ(pts.size(), 181u);
  const LineFit fit = fitLine(pts);
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(std::abs(fit.normal.x()), 1.0, 0.003);  // wall normal along x, within 0.25°
  EXPECT_NEAR(fit.normal.dot(fit.point) * (fit.normal.x() > 0 ? 1 : -1), 1.0, 0.003);
  EXPECT_NEAR(fit.length, 2.0, 0.05);  // y from −1 to 1
  // Range noise of σ projects onto the normal by cos(beam angle): between 0.7σ and σ.
  EXPECT_GT(fit.rms, 0.007);
  EXPECT_LT(fit.rms, 0.014);
}

}  // namespace
}  // namespace lidarmap::detect
