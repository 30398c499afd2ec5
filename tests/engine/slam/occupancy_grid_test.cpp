#include "slam/occupancy_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace lidarmap::slam {
namespace {

LaserScan oneBeam(float range, float angle = 0.0f) {
  LaserScan s;
  s.angle_min = angle;
  s.angle_increment = 0.01f;
  s.range_min = 0.1f;
  s.range_max = 20.0f;
  s.ranges = {range};
  return s;
}

double logit(double p) { return std::log(p / (1 - p)); }

TEST(OccupancyGrid, UpdateRuleFreeAlongTheBeamOccupiedAtTheEnd) {
  GridUpdateOptions o;
  o.endpoint_connect_distance = 0;
  OccupancyGrid g(0.1, 4.0, o);  // 0.1 m cells
  // A beam along +x from the centre of cell (i0, j0) to 1.05 m.
  const double x0 = g.originX() + 20 * 0.1 + 0.05, y0 = g.originY() + 20 * 0.1 + 0.05;
  g.update(oneBeam(1.0f), Pose2D{x0, y0, 0.0}, 0.1, 20.0);
  for (int i = 20; i < 30; ++i) EXPECT_NEAR(g.logOdds(i, 20), logit(0.4), 1e-6) << i;  // free
  EXPECT_NEAR(g.logOdds(30, 20), logit(0.9), 1e-6);                                  // endpoint
  EXPECT_EQ(g.logOdds(31, 20), 0.0f);                                                // beyond: unknown
  EXPECT_EQ(g.logOdds(25, 21), 0.0f);                                                // beside: unknown
  // A second pass adds log-odds (the Bayes update) and probabilities follow.
  g.update(oneBeam(1.0f), Pose2D{x0, y0, 0.0}, 0.1, 20.0);
  EXPECT_NEAR(g.logOdds(25, 20), 2 * logit(0.4), 1e-6);
  EXPECT_NEAR(g.logOdds(30, 20), 2 * logit(0.9), 1e-6);
  const double l = 2 * logit(0.9);
  EXPECT_NEAR(g.probability(30, 20), 1 - 1 / (1 + std::exp(l)), 1e-6);
  EXPECT_FALSE(g.known(31, 20));
  EXPECT_TRUE(g.known(30, 20));
}

TEST(OccupancyGrid, OneUpdatePerCellPerScanAndOccupiedWins) {
  GridUpdateOptions o;
  o.endpoint_connect_distance = 0;
  OccupancyGrid g(0.1, 4.0, o);
  const double x0 = g.originX() + 20.05 * 0.1 + 0.05 * 0, y0 = g.originY() + 2.05;
  LaserScan s = oneBeam(1.0f);
  s.ranges = {1.0f, 0.5f, 1.0f};  // three beams, nearly the same direction
  s.angle_increment = 0.0f;       // exactly the same direction
  g.update(s, Pose2D{x0, y0, 0.0}, 0.1, 20.0);
  const int end_i = static_cast<int>(std::floor(g.toMapX(x0 + 1.0)));
  const int mid_i = static_cast<int>(std::floor(g.toMapX(x0 + 0.5)));
  const int j = static_cast<int>(std::floor(g.toMapY(y0)));
  EXPECT_NEAR(g.logOdds(end_i, j), logit(0.9), 1e-6);  // once, not twice
  // The 0.5 m beam's endpoint is occupied although the other two beams pass through it.
  EXPECT_NEAR(g.logOdds(mid_i, j), logit(0.9), 1e-6);
  EXPECT_NEAR(g.logOdds(mid_i - 1, j), logit(0.4), 1e-6);  // free once
}

TEST(OccupancyGrid, NoReturnBeamsClearOnlyWhenAsked) {
  GridUpdateOptions clear;
  clear.no_return_clear_distance = 0.5;
  OccupancyGrid a(0.1, 4.0), b(0.1, 4.0, clear);
  for (OccupancyGrid* g : {&a, &b}) {
    g->update(oneBeam(0.0f), Pose2D{0.05, 0.05, 0.0}, 0.1, 20.0);
  }
  const int i = static_cast<int>(std::floor(a.toMapX(0.3))), j = static_cast<int>(std::floor(a.toMapY(0.05)));
  EXPECT_FALSE(a.known(i, j));
  EXPECT_NEAR(b.logOdds(i, j), logit(0.4), 1e-6);
  EXPECT_FALSE(b.known(static_cast<int>(std::floor(b.toMapX(0.75))), j));  // only 0.5 m
}

TEST(OccupancyGrid, DiagonalRayTracing) {
  GridUpdateOptions o;
  o.endpoint_connect_distance = 0;
  OccupancyGrid g(0.1, 4.0, o);
  const double x0 = g.originX() + 2.05, y0 = g.originY() + 2.05;
  g.update(oneBeam(static_cast<float>(std::sqrt(2.0) * 0.5), static_cast<float>(M_PI / 4)), Pose2D{x0, y0, 0}, 0.1, 20);
  for (int k = 0; k < 5; ++k) EXPECT_LT(g.logOdds(20 + k, 20 + k), 0.0f) << k;  // the diagonal is free
  EXPECT_GT(g.logOdds(25, 25), 0.0f);
}

TEST(OccupancyGrid, GrowsWhenTheRobotNearsTheEdge) {
  OccupancyGrid g(0.05, 4.0);
  const int w0 = g.width();
  g.update(oneBeam(3.0f), Pose2D{10.0, -7.0, M_PI / 2}, 0.1, 20.0);
  EXPECT_GT(g.width(), w0);
  // The endpoint (10, -4) is inside now and occupied; old content keeps its world position.
  const int i = static_cast<int>(std::floor(g.toMapX(10.0))), j = static_cast<int>(std::floor(g.toMapY(-4.0 + 0.01)));
  EXPECT_GT(g.logOdds(i, j), 0.0f);
  EXPECT_GT(g.memoryBytes(), 0u);
  GridUpdateOptions tiny;
  tiny.max_cells = 200 * 200;
  OccupancyGrid capped(0.05, 4.0, tiny);
  EXPECT_FALSE(capped.ensureContains(0, 0, 500, 500));
  EXPECT_EQ(capped.refusedGrowths(), 1u);
}

TEST(OccupancyGrid, JoinedEndpointsMakeAContinuousWall) {
  OccupancyGrid joined(0.05, 8.0), dots(0.05, 8.0, [] {
    GridUpdateOptions o;
    o.endpoint_connect_distance = 0;
    return o;
  }());
  // A wall 1 m to the left seen at grazing angles: endpoints ~25 cm apart at 3..4 m.
  LaserScan s;
  s.range_min = 0.1f;
  s.range_max = 20.0f;
  s.angle_min = static_cast<float>(std::atan2(1.0, 4.0));
  s.angle_increment = 0.015f;
  for (int k = 0; k < 20; ++k) s.ranges.push_back(static_cast<float>(1.0 / std::sin(s.angle(k))));
  joined.update(s, Pose2D{0.025, 0.025, 0}, 0.1, 20);
  dots.update(s, Pose2D{0.025, 0.025, 0}, 0.1, 20);
  auto occupiedRun = [](const OccupancyGrid& g) {
    const int j = static_cast<int>(std::floor(g.toMapY(1.0 + 1e-3)));
    int count = 0;
    for (double x = 3.2; x < 3.8; x += 0.05) count += g.logOdds(static_cast<int>(std::floor(g.toMapX(x))), j) > 0 ? 1 : 0;
    return count;
  };
  EXPECT_GE(occupiedRun(joined), 11);  // every cell of the wall row
  EXPECT_LT(occupiedRun(dots), 11);
}

TEST(OccupancyGrid, InterpolationAndGradientMatchFiniteDifferences) {
  OccupancyGrid g(0.05, 2.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-4, 4);
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i) g.setLogOdds(i, j, u(rng));
  std::uniform_real_distribution<double> p(5.0, g.width() - 5.0);
  for (int k = 0; k < 200; ++k) {
    const double x = p(rng), y = p(rng);
    double dx, dy;
    const double m = g.interpolate(x, y, &dx, &dy);
    const double h = 1e-5;
    const double fx = (g.interpolate(x + h, y) - g.interpolate(x - h, y)) / (2 * h);
    const double fy = (g.interpolate(x, y + h) - g.interpolate(x, y - h)) / (2 * h);
    // Inside a cell the interpolation is smooth: the analytic gradient matches.
    if (std::abs(x - 0.5 - std::round(x - 0.5)) > 2 * h && std::abs(y - 0.5 - std::round(y - 0.5)) > 2 * h) {
      EXPECT_NEAR(dx, fx, 1e-6);
      EXPECT_NEAR(dy, fy, 1e-6);
    }
    EXPECT_GE(m, 0.0);
    EXPECT_LE(m, 1.0);
  }
  // At a cell centre the value is the cell's probability.
  EXPECT_NEAR(g.interpolate(10.5, 12.5), g.probability(10, 12), 1e-9);
}

}  // namespace
}  // namespace lidarmap::slam
