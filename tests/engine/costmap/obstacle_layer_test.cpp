#include "costmap/obstacle_layer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "costmap/inflation_layer.h"
#include "costmap/layered_costmap.h"
#include "costmap_test_support.h"
#include "sim/robot_path.h"
#include "sim/simulated_scanner.h"

namespace lidarmap::costmap {
namespace {

using testing::castScan;
using testing::countCells;
using testing::nearestCentre;
using testing::uniformScan;

// A 10 m x 10 m costmap at 0.05 m centred on the origin with one obstacle layer.
struct Scene {
  std::unique_ptr<LayeredCostmap> costmap;
  std::shared_ptr<ObstacleLayer> obstacles;

  explicit Scene(ObstacleLayerOptions options = {}, bool track_unknown = false) {
    CostmapOptions o;
    o.resolution = 0.05;
    o.width = o.height = 10.0;
    o.origin_x = o.origin_y = -5.0;
    o.track_unknown_space = track_unknown;
    o.robot_radius = 0.25;
    o.footprint_padding = 0.0;
    costmap = std::make_unique<LayeredCostmap>(o);
    obstacles = std::make_shared<ObstacleLayer>(options);
    costmap->addLayer(obstacles);
  }
  void take(const LaserScan& scan, const Pose2D& sensor = {}) {
    obstacles->addScan(scan, sensor);
    costmap->updateMap(sensor.x, sensor.y, sensor.theta);
  }
  uint8_t at(double x, double y) const {
    int i = 0, j = 0;
    EXPECT_TRUE(costmap->costmap().worldToMap(x, y, i, j));
    return costmap->costmap().getCost(i, j);
  }
};

std::vector<sim::Circle> legsAt(double x, double y) {
  return {{x, y + 0.12, 0.06}, {x, y - 0.12, 0.06}};
}

// Lethal cells of `c` farther than `tolerance` from the surface of every circle.
int strayLethalCells(const Costmap2D& c, const std::vector<sim::Circle>& legs, double tolerance) {
  int n = 0;
  for (int j = 0; j < c.sizeY(); ++j)
    for (int i = 0; i < c.sizeX(); ++i)
      if (c.getCost(i, j) == kLethalObstacle && nearestCentre(c, i, j, legs) > 0.06 + tolerance)
        ++n;
  return n;
}

TEST(ObstacleLayerTest, APersonWalkingByIsMarkedThenCleared) {
  const sim::World room = sim::World::builtin("room");  // walls 3-4 m away: beyond obstacle_range
  Scene s;
  const Costmap2D& master = s.costmap->costmap();
  for (double y : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
    const auto legs = legsAt(1.5, y);
    s.take(castScan(room, {}, legs));
    // Both legs are marked where the beams hit them ...
    for (const sim::Circle& leg : legs) {
      int near = 0;
      for (int j = 0; j < master.sizeY(); ++j)
        for (int i = 0; i < master.sizeX(); ++i)
          near +=
              master.getCost(i, j) == kLethalObstacle && nearestCentre(master, i, j, {leg}) < 0.1;
      EXPECT_GE(near, 2) << "leg at " << leg.cx << ", " << leg.cy;
    }
    // ... and nothing is left where the person was before.
    EXPECT_EQ(strayLethalCells(master, legs, 0.075), 0) << "person at y = " << y;
    EXPECT_GT(countCells(master, kLethalObstacle), 4);
  }
  // The person walks off to a corner 4.3 m away, beyond obstacle_range: the costmap is empty.
  s.take(castScan(room, {}, legsAt(3.5, 2.5)));
  EXPECT_EQ(countCells(master, kLethalObstacle), 0);
  EXPECT_EQ(countCells(*s.obstacles->grid(), kLethalObstacle), 0);
  EXPECT_EQ(s.obstacles->stats().scans, 6u);
}

TEST(ObstacleLayerTest, SimulatedPeopleLeaveNoTrail) {
  // The lab with three walking people, seen from a standing robot with the LMS100's noise.
  const sim::World lab = sim::World::builtin("lab");
  sim::SimOptions sim_options;
  sim_options.people = 3;
  sim_options.seed = 5;
  const Pose2D standing{3.2, 0.2, M_PI / 2};
  sim::SimulatedScanner scanner(lab, sim::RobotPath::stationary(standing), sim_options);
  Scene s;
  const Costmap2D& grid = *s.obstacles->grid();
  const sim::BeamGeometry beams;
  auto distanceToWorld = [&](double x, double y) {
    double best = std::numeric_limits<double>::infinity();
    for (const sim::Segment& g : lab.segments()) {
      const double ex = g.x1 - g.x0, ey = g.y1 - g.y0, l2 = ex * ex + ey * ey;
      const double u =
          l2 > 0 ? std::clamp(((x - g.x0) * ex + (y - g.y0) * ey) / l2, 0.0, 1.0) : 0.0;
      best = std::min(best, std::hypot(g.x0 + u * ex - x, g.y0 + u * ey - y));
    }
    for (const sim::Circle& c : lab.circles()) {
      best = std::min(best, std::abs(std::hypot(x - c.cx, y - c.cy) - c.r));
    }
    return best;
  };
  // Whether a leg stands between the sensor and (x, y): a cell in its shadow cannot be cleared.
  auto shadowed = [&](double x, double y, const std::vector<sim::Circle>& legs) {
    const double ex = x - standing.x, ey = y - standing.y, l2 = ex * ex + ey * ey;
    for (const sim::Circle& c : legs) {
      const double u = ((c.cx - standing.x) * ex + (c.cy - standing.y) * ey) / l2;
      if (u <= 0.0 || u >= 1.0) continue;
      const double d = std::hypot(standing.x + u * ex - c.cx, standing.y + u * ey - c.cy);
      if (d < c.r + 0.08) return true;
    }
    return false;
  };
  int person_cells = 0, shadow_cells = 0;
  for (uint64_t k = 0; k < 1500; ++k) {  // 30 s at 50 Hz
    const sim::SimulatedScan sc = scanner.scan(k, beams);
    s.take(sc.scan, sc.truth);
    if (k % 50 != 49) continue;
    int stray = 0;
    for (int j = 0; j < grid.sizeY(); ++j) {
      for (int i = 0; i < grid.sizeX(); ++i) {
        if (grid.getCost(i, j) != kLethalObstacle) continue;
        double x = 0, y = 0;
        grid.mapToWorld(i, j, x, y);
        if (distanceToWorld(x, y) <= 0.1) continue;  // a table leg, a wall, the bin
        if (nearestCentre(grid, i, j, sc.people) <= 0.25) {
          ++person_cells;  // on a person now
        } else if (shadowed(x, y, sc.people)) {
          ++shadow_cells;  // where a person was, now hidden behind one
        } else {
          ++stray;
        }
      }
    }
    EXPECT_EQ(stray, 0) << "at scan " << k;
  }
  EXPECT_GT(person_cells, 0);  // the people were seen
  // The people leave: one scan of the empty lab clears every cell they left behind.
  s.take(castScan(lab, standing), standing);
  for (int j = 0; j < grid.sizeY(); ++j) {
    for (int i = 0; i < grid.sizeX(); ++i) {
      if (grid.getCost(i, j) != kLethalObstacle) continue;
      double x = 0, y = 0;
      grid.mapToWorld(i, j, x, y);
      EXPECT_LE(distanceToWorld(x, y), 0.1) << "cell at " << x << ", " << y;
    }
  }
  std::printf("[          ] person cells %d, shadowed cells %d over 30 checks\n", person_cells,
              shadow_cells);
}

TEST(ObstacleLayerTest, RangesLimitMarkingAndClearing) {
  // One beam straight ahead per scan.
  Scene s;
  s.take(uniformScan(1, 0.0f, 0.01f, 2.4f));
  EXPECT_EQ(s.at(2.41, 0.01), kLethalObstacle);
  s.take(uniformScan(1, 0.0f, 0.01f, 2.6f));  // beyond obstacle_range 2.5: not marked ...
  EXPECT_EQ(s.at(2.61, 0.01), kFreeSpace);
  EXPECT_EQ(s.at(2.41, 0.01), kFreeSpace);  // ... but the beam clears what it passes
  s.take(uniformScan(1, 0.0f, 0.01f, 1.0f));
  s.take(uniformScan(1, 0.0f, 0.01f, 3.8f));  // clears only up to raytrace_range 3.0
  EXPECT_EQ(s.at(1.01, 0.01), kFreeSpace);
  s.take(uniformScan(1, 0.0f, 0.01f, 2.0f));
  s.take(uniformScan(1, 0.0f, 0.01f, 2.0f));
  EXPECT_EQ(s.at(2.01, 0.01), kLethalObstacle);  // the endpoint's own cell is not cleared
}

TEST(ObstacleLayerTest, NoReturnBeamsClearOnlyWithInfIsValid) {
  for (bool inf_is_valid : {false, true}) {
    ObstacleLayerOptions o;
    o.inf_is_valid = inf_is_valid;
    Scene s(o);
    LaserScan two = uniformScan(2, 0.0f, 0.0f, 2.0f);  // two beams straight ahead
    two.ranges[1] = 2.4f;
    s.take(two);
    ASSERT_EQ(s.at(2.01, 0.01), kLethalObstacle);
    s.take(uniformScan(1, 0.0f, 0.01f, 0.0f));  // a no-return beam
    EXPECT_EQ(s.at(2.01, 0.01), inf_is_valid ? kFreeSpace : kLethalObstacle);
    EXPECT_EQ(s.at(2.41, 0.01), inf_is_valid ? kFreeSpace : kLethalObstacle);
  }
  ObstacleLayerOptions o;
  o.inf_is_valid = true;
  o.obstacle_range = 4.0;
  Scene s(o);
  s.take(uniformScan(1, 0.0f, 0.01f, 3.5f));
  s.take(uniformScan(1, 0.0f, 0.01f, 0.0f));
  EXPECT_EQ(s.at(3.51, 0.01), kLethalObstacle);  // beyond raytrace_range 3.0
  EXPECT_EQ(s.obstacles->stats().ignored_beams, 0u);
  s.take(uniformScan(1, 0.0f, 0.01f, 25.0f));  // out of range_max: ignored and counted
  EXPECT_EQ(s.obstacles->stats().ignored_beams, 1u);
}

TEST(ObstacleLayerTest, FootprintClearing) {
  for (bool clearing : {false, true}) {
    ObstacleLayerOptions o;
    o.footprint_clearing_enabled = clearing;
    Scene s(o);
    s.take(uniformScan(1, 0.0f, 0.01f, 0.15f));  // something inside the 0.25 m robot
    EXPECT_EQ(s.at(0.16, 0.01), clearing ? kFreeSpace : kLethalObstacle);
  }
}

TEST(ObstacleLayerTest, TrackUnknownAndCombination) {
  ObstacleLayerOptions o;
  Scene s(o, /*track_unknown=*/true);
  s.take(uniformScan(1, 0.0f, 0.01f, 2.0f));
  EXPECT_EQ(s.at(1.0, 0.01), kFreeSpace);  // cleared
  EXPECT_EQ(s.at(2.01, 0.01), kLethalObstacle);
  EXPECT_EQ(s.at(1.0, 1.0), kNoInformation);  // never seen
  EXPECT_EQ(s.obstacles->grid()->defaultValue(), kNoInformation);
  o.track_unknown_space = false;  // the layer's own setting wins over the costmap's
  Scene f(o, true);
  EXPECT_EQ(f.obstacles->grid()->defaultValue(), kFreeSpace);
}

TEST(ObstacleLayerTest, RollingWindowKeepsObstaclesInPlace) {
  CostmapOptions o;
  o.resolution = 0.05;
  o.width = o.height = 4.0;
  o.rolling_window = true;
  o.robot_radius = 0.2;
  LayeredCostmap costmap(o);
  auto obstacles = std::make_shared<ObstacleLayer>();
  costmap.addLayer(obstacles);
  costmap.addLayer(std::make_shared<InflationLayer>());
  obstacles->addScan(uniformScan(1, 0.0f, 0.01f, 1.0f), {0.0, 0.0, 0.0});
  costmap.updateMap(0.0, 0.0, 0.0);
  int i = 0, j = 0;
  ASSERT_TRUE(costmap.costmap().worldToMap(1.01, 0.01, i, j));
  EXPECT_EQ(costmap.costmap().getCost(i, j), kLethalObstacle);
  costmap.updateMap(0.63, 0.31, 0.0);  // the robot moves; no new scan
  EXPECT_NEAR(costmap.costmap().originX(), 0.63 - 2.0, 0.05);
  ASSERT_TRUE(costmap.costmap().worldToMap(1.01, 0.01, i, j));
  EXPECT_EQ(costmap.costmap().getCost(i, j), kLethalObstacle);
  ASSERT_TRUE(obstacles->grid()->worldToMap(1.01, 0.01, i, j));
  EXPECT_EQ(obstacles->grid()->getCost(i, j), kLethalObstacle);
  EXPECT_EQ(countCells(costmap.costmap(), kLethalObstacle), 1);
  costmap.updateMap(5.0, 0.0, 0.0);  // far away: the obstacle has left the window
  EXPECT_EQ(countCells(costmap.costmap(), kLethalObstacle), 0);
}

}  // namespace
}  // namespace lidarmap::costmap
