#include "costmap/layered_costmap.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

namespace lidarmap::costmap {
namespace {

// Records its calls in a shared log and grows the bounds by a box of its own.
class RecordingLayer : public Layer {
 public:
  RecordingLayer(std::string name, std::vector<std::string>* log, double x0, double y0, double x1,
                 double y1)
      : Layer(std::move(name)), log_(log), box_{x0, y0, x1, y1} {}

  void updateBounds(double robot_x, double robot_y, double, double* min_x, double* min_y,
                    double* max_x, double* max_y) override {
    log_->push_back(name() + ".updateBounds(" + std::to_string(robot_x) + "," +
                    std::to_string(robot_y) + ")");
    touch(box_[0], box_[1], min_x, min_y, max_x, max_y);
    touch(box_[2], box_[3], min_x, min_y, max_x, max_y);
  }
  void updateCosts(Costmap2D& master, int min_i, int min_j, int max_i, int max_j) override {
    log_->push_back(name() + ".updateCosts[" + std::to_string(min_i) + "," + std::to_string(min_j) +
                    "," + std::to_string(max_i) + "," + std::to_string(max_j) + ")");
    seen_master_ = master.getCost(min_i, min_j);
  }
  void matchSize() override { log_->push_back(name() + ".matchSize"); }
  void onFootprintChanged() override { log_->push_back(name() + ".onFootprintChanged"); }
  uint8_t seen_master_ = 0;

 private:
  std::vector<std::string>* log_;
  double box_[4];
};

// Breaks the contract: moves the lower bound up.
class ShrinkingLayer : public Layer {
 public:
  ShrinkingLayer() : Layer("shrinker") {}
  void updateBounds(double, double, double, double* min_x, double*, double*, double*) override {
    *min_x += 0.5;
  }
  void updateCosts(Costmap2D&, int, int, int, int) override {}
};

CostmapOptions tenByTen() {
  CostmapOptions o;
  o.resolution = 0.1;
  o.width = 10.0;
  o.height = 10.0;
  return o;
}

TEST(LayeredCostmapTest, CallOrderOfTheTwoPasses) {
  std::vector<std::string> log;
  LayeredCostmap costmap(tenByTen());
  costmap.addLayer(std::make_shared<RecordingLayer>("a", &log, 1.0, 1.0, 2.0, 2.0));
  costmap.addLayer(std::make_shared<RecordingLayer>("b", &log, 1.5, 0.5, 3.0, 1.5));
  costmap.addLayer(std::make_shared<RecordingLayer>("c", &log, 1.2, 1.2, 1.3, 1.3));
  EXPECT_EQ(log, (std::vector<std::string>{"a.matchSize", "a.onFootprintChanged", "b.matchSize",
                                           "b.onFootprintChanged", "c.matchSize",
                                           "c.onFootprintChanged"}));
  log.clear();
  costmap.updateMap(4.0, 5.0, 0.0);
  // All bounds first, in order, then all costs, in order; the window is the union box
  // [1.0, 3.0] x [0.5, 2.0] in cells, upper bounds excluded: [10, 31) x [5, 21).
  EXPECT_EQ(log, (std::vector<std::string>{
                     "a.updateBounds(4.000000,5.000000)", "b.updateBounds(4.000000,5.000000)",
                     "c.updateBounds(4.000000,5.000000)", "a.updateCosts[10,5,31,21)",
                     "b.updateCosts[10,5,31,21)", "c.updateCosts[10,5,31,21)"}));
  const LayeredCostmap::Window w = costmap.lastUpdateWindow();
  EXPECT_EQ(w.x0, 10);
  EXPECT_EQ(w.y0, 5);
  EXPECT_EQ(w.xn, 31);
  EXPECT_EQ(w.yn, 21);
  EXPECT_EQ(costmap.boundsShrinkCount(), 0u);
  EXPECT_TRUE(costmap.warnings().empty());
}

TEST(LayeredCostmapTest, DisabledLayersAreSkipped) {
  std::vector<std::string> log;
  LayeredCostmap costmap(tenByTen());
  auto a = std::make_shared<RecordingLayer>("a", &log, 1.0, 1.0, 2.0, 2.0);
  auto b = std::make_shared<RecordingLayer>("b", &log, 1.0, 1.0, 2.0, 2.0);
  costmap.addLayer(a);
  costmap.addLayer(b);
  b->setEnabled(false);
  log.clear();
  costmap.updateMap(0.0, 0.0, 0.0);
  EXPECT_EQ(log, (std::vector<std::string>{"a.updateBounds(0.000000,0.000000)",
                                           "a.updateCosts[10,10,21,21)"}));
  EXPECT_EQ(costmap.layer("b"), b.get());
  EXPECT_EQ(costmap.layer("nope"), nullptr);
}

TEST(LayeredCostmapTest, AShrinkingBoundIsReported) {
  std::vector<std::string> log;
  LayeredCostmap costmap(tenByTen());
  costmap.addLayer(std::make_shared<RecordingLayer>("a", &log, 1.0, 1.0, 2.0, 2.0));
  costmap.addLayer(std::make_shared<ShrinkingLayer>());
  costmap.updateMap(0.0, 0.0, 0.0);
  EXPECT_EQ(costmap.boundsShrinkCount(), 1u);
  ASSERT_EQ(costmap.warnings().size(), 1u);
  EXPECT_NE(costmap.warnings()[0].find("'shrinker'"), std::string::npos) << costmap.warnings()[0];
  EXPECT_NE(costmap.warnings()[0].find("shrank"), std::string::npos);
  costmap.updateMap(0.0, 0.0, 0.0);
  EXPECT_EQ(costmap.boundsShrinkCount(), 2u);
}

TEST(LayeredCostmapTest, MasterIsResetInsideTheWindowOnly) {
  std::vector<std::string> log;
  CostmapOptions o = tenByTen();
  o.track_unknown_space = true;
  LayeredCostmap costmap(o);
  auto a = std::make_shared<RecordingLayer>("a", &log, 1.0, 1.0, 2.0, 2.0);
  costmap.addLayer(a);
  EXPECT_EQ(costmap.costmap().defaultValue(), kNoInformation);
  costmap.costmap().setCost(10, 10, kLethalObstacle);
  costmap.costmap().setCost(50, 50, kLethalObstacle);
  costmap.updateMap(0.0, 0.0, 0.0);
  EXPECT_EQ(a->seen_master_, kNoInformation);                     // reset before the layers write
  EXPECT_EQ(costmap.costmap().getCost(50, 50), kLethalObstacle);  // outside: untouched
}

TEST(LayeredCostmapTest, RollingWindowFollowsTheRobot) {
  CostmapOptions o = tenByTen();
  o.width = 4.0;
  o.height = 2.0;
  o.rolling_window = true;
  LayeredCostmap costmap(o);
  std::vector<std::string> log;
  costmap.addLayer(std::make_shared<RecordingLayer>("a", &log, 0, 0, 0, 0));
  costmap.updateMap(10.0, -3.0, 0.0);
  EXPECT_NEAR(costmap.costmap().originX(), 8.0, 1e-9);
  EXPECT_NEAR(costmap.costmap().originY(), -4.0, 1e-9);
  EXPECT_EQ(costmap.costmap().sizeX(), 40);
  EXPECT_EQ(costmap.costmap().sizeY(), 20);
}

TEST(LayeredCostmapTest, FootprintFromOptions) {
  CostmapOptions o;
  EXPECT_DOUBLE_EQ(LayeredCostmap(o).inscribedRadius(), 0.47);  // 0.46 + padding 0.01
  o.footprint = labRobotPolygon();
  o.footprint_padding = 0.0;
  LayeredCostmap lab(o);
  EXPECT_DOUBLE_EQ(lab.inscribedRadius(), 0.19);
  EXPECT_FALSE(lab.footprint().isCircle());
  o.resolution = -1;
  EXPECT_FALSE(validate(o));
  EXPECT_EQ(cellsFor(0.3, 0.1), 3);
}

}  // namespace
}  // namespace lidarmap::costmap
