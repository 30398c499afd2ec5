#include "costmap/inflation_layer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "costmap/costmap_params.h"
#include "costmap/layered_costmap.h"
#include "costmap/static_layer.h"
#include "costmap_test_support.h"

namespace lidarmap::costmap {
namespace {

using testing::countCells;

// A 3 m x 3 m map at 0.05 m with the given occupied cells, a circular robot of `robot_radius`
// (no padding), a static layer and an inflation layer of `inflation_radius`.
struct Scene {
  std::unique_ptr<LayeredCostmap> costmap;
  std::shared_ptr<InflationLayer> inflation;

  Scene(const std::vector<std::pair<int, int>>& occupied, double robot_radius,
        double inflation_radius, int size = 60) {
    CostmapOptions o;
    o.resolution = 0.05;
    o.robot_radius = robot_radius;
    o.footprint_padding = 0.0;
    costmap = std::make_unique<LayeredCostmap>(o);
    io::OccupancyMap map;
    map.width = map.height = size;
    map.resolution = 0.05;
    map.data.assign(static_cast<std::size_t>(size * size), 0);
    for (auto [i, j] : occupied) map.at(i, j) = 100;
    auto st = std::make_shared<StaticLayer>();
    EXPECT_TRUE(st->setMap(map));
    costmap->addLayer(st);
    InflationOptions io;
    io.inflation_radius = inflation_radius;
    inflation = std::make_shared<InflationLayer>(io);
    costmap->addLayer(inflation);
    costmap->updateMap(0.0, 0.0, 0.0);
  }
  uint8_t at(int i, int j) const { return costmap->costmap().getCost(i, j); }
};

TEST(InflationLayerTest, CostFunctionAsCostmap2d) {
  EXPECT_EQ(inflationCost(0.0, 0.2, 10.0), 254);
  EXPECT_EQ(inflationCost(0.05, 0.2, 10.0), 253);
  EXPECT_EQ(inflationCost(0.2, 0.2, 10.0), 253);  // <= inscribed radius
  // (unsigned char)(252 * exp(-10 * (d - 0.2))), truncated.
  EXPECT_EQ(inflationCost(0.25, 0.2, 10.0), 152);  // 152.85
  EXPECT_EQ(inflationCost(0.30, 0.2, 10.0), 92);   // 92.71
  EXPECT_EQ(inflationCost(0.55, 0.2, 10.0), 7);    // 7.61
  EXPECT_EQ(inflationCost(0.60, 0.2, 10.0), 4);    // 4.62, beyond the radius is the layer's cut
  for (double d = 0.21; d < 1.0; d += 0.013) {
    EXPECT_EQ(inflationCost(d, 0.2, 3.0), static_cast<uint8_t>(252.0 * std::exp(-3.0 * (d - 0.2))));
  }
}

TEST(InflationLayerTest, CostsAroundOneLethalCell) {
  // Inscribed radius 0.2 m = 4 cells, inflation radius 0.55 m = 11 cells.
  Scene s({{30, 30}}, 0.2, 0.55);
  EXPECT_EQ(s.at(30, 30), 254);  // the lethal cell
  EXPECT_EQ(s.at(31, 30), 253);  // 1 cell
  EXPECT_EQ(s.at(30, 32), 253);  // 2 cells
  EXPECT_EQ(s.at(27, 30), 253);  // 3 cells
  EXPECT_EQ(s.at(34, 30), 253);  // 4 cells = the inscribed radius
  EXPECT_EQ(s.at(35, 30), 152);  // 5 cells, 0.25 m
  EXPECT_EQ(s.at(33, 34), 152);  // (3, 4): also exactly 5 cells
  EXPECT_EQ(s.at(30, 24), 92);   // 6 cells, 0.30 m
  EXPECT_EQ(s.at(37, 38), 9);    // (7, 8): 0.5315 m, 252 exp(-3.315) = 9.15
  EXPECT_EQ(s.at(40, 33), 10);   // (10, 3): 0.5220 m
  EXPECT_EQ(s.at(41, 30), 7);    // 11 cells = the inflation radius: still inflated
  EXPECT_EQ(s.at(19, 30), 7);
  EXPECT_EQ(s.at(42, 30), 0);  // 12 cells, 0.60 m: beyond the radius
  EXPECT_EQ(s.at(38, 38), 0);  // (8, 8): 0.5657 m > 0.55 m
  // Every cell equals the formula of its exact distance.
  for (int j = 0; j < 60; ++j) {
    for (int i = 0; i < 60; ++i) {
      const double d = std::hypot(i - 30, j - 30) * 0.05;
      const uint8_t expected = d <= 0.55 + 1e-9 ? inflationCost(d, 0.2, 10.0) : 0;
      ASSERT_EQ(s.at(i, j), expected) << i << "," << j;
    }
  }
}

TEST(InflationLayerTest, GradientAtOneTwoThreeCells) {
  // A small robot (inscribed radius 0.07 m) shows the fall-off right next to the obstacle.
  Scene s({{30, 30}}, 0.07, 0.55);
  EXPECT_EQ(s.at(30, 30), 254);
  EXPECT_EQ(s.at(31, 30), 253);  // 0.05 m <= 0.07 m
  EXPECT_EQ(s.at(32, 30), 186);  // 0.10 m: 252 exp(-0.3) = 186.69
  EXPECT_EQ(s.at(33, 30), 113);  // 0.15 m: 252 exp(-0.8) = 113.23
  EXPECT_EQ(s.at(34, 30), 68);   // 0.20 m: 252 exp(-1.3) = 68.68
  EXPECT_EQ(s.at(41, 30), 2);    // 0.55 m: 252 exp(-4.8) = 2.07
}

TEST(InflationLayerTest, NarrowCorridorIsImpassable) {
  // Walls along rows 20 and 27: the cells between lie at most 3 cells (0.15 m) from a wall,
  // inside the inscribed radius 0.2 m; the free gap (0.30 m) is narrower than the robot (0.40 m).
  std::vector<std::pair<int, int>> walls;
  for (int i = 0; i < 60; ++i) {
    walls.push_back({i, 20});
    walls.push_back({i, 27});
    walls.push_back({i, 40});  // a second corridor, rows 27..40, wide enough
  }
  Scene s(walls, 0.2, 0.55);
  for (int i = 0; i < 60; ++i) {
    for (int j = 21; j <= 26; ++j) ASSERT_GE(s.at(i, j), 253) << i << "," << j;
    // The wide corridor's centre rows (6 cells = 0.30 m from the nearer wall) are passable.
    EXPECT_LT(s.at(i, 33), 253);
    EXPECT_LT(s.at(i, 34), 253);
  }
}

TEST(InflationLayerTest, LabRobotInflation) {
  // The lab robot: inscribed radius 0.19 + 0.01 padding = 0.20 m, inflation radius 0.2 m: a
  // 4-cell band of 253 and nothing beyond.
  CostmapParams p = labRobotCostmapParams();
  EXPECT_DOUBLE_EQ(p.inflation_layer.inflation_radius, 0.2);
  Scene s({{30, 30}}, 0.2, 0.2);
  EXPECT_EQ(s.at(34, 30), 253);
  EXPECT_EQ(s.at(35, 30), 0);
  EXPECT_EQ(countCells(s.costmap->costmap(), 253), 48);  // cells with 0 < dx^2 + dy^2 <= 16
}

TEST(InflationLayerTest, ClearsWhenTheObstacleGoesAndLimitsTheWindow) {
  CostmapOptions o;
  o.resolution = 0.05;
  o.width = o.height = 5.0;
  o.robot_radius = 0.2;
  o.footprint_padding = 0.0;
  LayeredCostmap costmap(o);
  // A layer whose single lethal cell the test moves around.
  class Dot : public Layer {
   public:
    Dot() : Layer("dot") {}
    int i = 20, j = 20, last_i = 20, last_j = 20;
    void updateBounds(double, double, double, double* x0, double* y0, double* x1,
                      double* y1) override {
      for (auto [ci, cj] : {std::pair{i, j}, std::pair{last_i, last_j}}) {
        touch((ci + 0.5) * 0.05, (cj + 0.5) * 0.05, x0, y0, x1, y1);
      }
    }
    void updateCosts(Costmap2D& m, int, int, int, int) override {
      m.setCost(i, j, kLethalObstacle);
      last_i = i;
      last_j = j;
    }
  };
  auto dot = std::make_shared<Dot>();
  costmap.addLayer(dot);
  auto inflation = std::make_shared<InflationLayer>();
  costmap.addLayer(inflation);
  costmap.updateMap(0, 0, 0);  // the first update inflates everything
  EXPECT_EQ(costmap.lastUpdateWindow().x0, 0);
  EXPECT_EQ(costmap.lastUpdateWindow().xn, 100);
  EXPECT_EQ(costmap.costmap().getCost(25, 20), 152);

  dot->i = 70;
  dot->j = 60;
  costmap.updateMap(0, 0, 0);
  // The window: both dots' cells plus 0.55 m, joined with the last box plus 0.55 m.
  const LayeredCostmap::Window w = costmap.lastUpdateWindow();
  EXPECT_EQ(w.x0, 9);
  EXPECT_EQ(w.y0, 9);
  EXPECT_EQ(w.xn, 82);
  EXPECT_EQ(w.yn, 72);
  EXPECT_EQ(costmap.costmap().getCost(20, 20), 0);  // the old obstacle's inflation is gone
  EXPECT_EQ(costmap.costmap().getCost(25, 20), 0);
  EXPECT_EQ(costmap.costmap().getCost(75, 60), 152);
  EXPECT_EQ(countCells(costmap.costmap(), kLethalObstacle), 1);
  EXPECT_EQ(inflation->grid()->getCost(75, 60), 152);  // the layer's own costs, for export
}

TEST(InflationLayerTest, UnknownCells) {
  CostmapOptions o;
  o.resolution = 0.05;
  o.width = o.height = 2.0;
  o.robot_radius = 0.1;
  o.footprint_padding = 0.0;
  o.track_unknown_space = true;
  for (bool inflate_unknown : {false, true}) {
    LayeredCostmap costmap(o);
    io::OccupancyMap map;
    map.width = map.height = 40;
    map.resolution = 0.05;
    map.data.assign(1600, -1);
    map.at(20, 20) = 100;
    auto st = std::make_shared<StaticLayer>();
    ASSERT_TRUE(st->setMap(map));
    costmap.addLayer(st);
    InflationOptions io;
    io.inflate_unknown = inflate_unknown;
    costmap.addLayer(std::make_shared<InflationLayer>(io));
    costmap.updateMap(0, 0, 0);
    EXPECT_EQ(costmap.costmap().getCost(22, 20), 253);  // inscribed: always written
    EXPECT_EQ(costmap.costmap().getCost(24, 20), inflate_unknown ? 92 : 255);
    EXPECT_EQ(costmap.costmap().getCost(35, 35), 255);  // beyond the radius: unknown stays
  }
}

TEST(InflationLayerTest, OptionsChangeTakesEffectAtTheNextUpdate) {
  Scene s({{30, 30}}, 0.2, 0.55);
  EXPECT_EQ(s.at(35, 30), 152);
  InflationOptions o = s.inflation->options();
  o.cost_scaling_factor = 3.0;
  ASSERT_TRUE(s.inflation->setOptions(o));
  s.costmap->updateMap(0, 0, 0);
  EXPECT_EQ(s.at(35, 30), static_cast<uint8_t>(252.0 * std::exp(-3.0 * 0.05)));  // 216
  o.inflation_radius = -1.0;
  EXPECT_FALSE(s.inflation->setOptions(o));
}

}  // namespace
}  // namespace lidarmap::costmap
