#include "costmap/static_layer.h"

#include <gtest/gtest.h>

#include <memory>

#include "costmap/layered_costmap.h"
#include "io/map_file.h"
#include "testing/test_data.h"

namespace lidarmap::costmap {
namespace {

uint8_t interpret(const StaticLayerOptions& o, int8_t v) {
  return StaticLayer(o).interpretValue(static_cast<uint8_t>(v));
}

TEST(StaticLayerTest, InterpretValueTrinary) {
  StaticLayerOptions o;  // costmap_2d's defaults: threshold 100, unknown -1, trinary, tracked
  EXPECT_EQ(interpret(o, 0), kFreeSpace);
  EXPECT_EQ(interpret(o, 50), kFreeSpace);
  EXPECT_EQ(interpret(o, 99), kFreeSpace);
  EXPECT_EQ(interpret(o, 100), kLethalObstacle);
  EXPECT_EQ(interpret(o, -1), kNoInformation);
  o.track_unknown_space = false;
  EXPECT_EQ(interpret(o, -1), kFreeSpace);
  o.lethal_cost_threshold = 65;
  EXPECT_EQ(interpret(o, 64), kFreeSpace);
  EXPECT_EQ(interpret(o, 65), kLethalObstacle);
}

TEST(StaticLayerTest, InterpretValueScaled) {
  StaticLayerOptions o;
  o.trinary_costmap = false;
  EXPECT_EQ(interpret(o, 0), 0);
  EXPECT_EQ(interpret(o, 1), 2);     // 1 / 100 * 254 = 2.54
  EXPECT_EQ(interpret(o, 50), 127);  // 127.0
  EXPECT_EQ(interpret(o, 99), 251);  // 251.46
  EXPECT_EQ(interpret(o, 100), kLethalObstacle);
  EXPECT_EQ(interpret(o, -1), kNoInformation);
  o.lethal_cost_threshold = 65;
  EXPECT_EQ(interpret(o, 64), 250);  // 64 / 65 * 254 = 250.09
  // A map that calls 50 unknown (unknown_cost_value compares the raw value).
  o.unknown_cost_value = 50;
  EXPECT_EQ(interpret(o, 50), kNoInformation);
  EXPECT_EQ(interpret(o, -1), kLethalObstacle);  // -1 reads as 255 >= 65, as in costmap_2d
}

TEST(StaticLayerTest, LoadedMapFileSizesTheMaster) {
  auto loaded = io::loadMap(lidarmap::testing::testDataPath("maps/tiny_20x10.yaml"));
  ASSERT_TRUE(loaded) << loaded.error();
  const io::OccupancyMap& map = loaded->map;
  LayeredCostmap costmap;  // 10 m x 10 m at 0.05 until the map arrives
  auto layer = std::make_shared<StaticLayer>();
  ASSERT_TRUE(layer->setMap(map));
  costmap.addLayer(layer);
  costmap.updateMap(0, 0, 0);
  const Costmap2D& m = costmap.costmap();
  EXPECT_EQ(m.sizeX(), 20);
  EXPECT_EQ(m.sizeY(), 10);
  EXPECT_DOUBLE_EQ(m.resolution(), 0.1);
  EXPECT_DOUBLE_EQ(m.originX(), -1.0);
  EXPECT_DOUBLE_EQ(m.originY(), -0.5);
  int counts[3] = {0, 0, 0};
  for (int j = 0; j < 10; ++j) {
    for (int i = 0; i < 20; ++i) {
      const int8_t v = map.at(i, j);
      const uint8_t expected = v == 100 ? kLethalObstacle : (v == 0 ? kFreeSpace : kNoInformation);
      ASSERT_EQ(m.getCost(i, j), expected) << i << "," << j;
      ++counts[v == 100 ? 0 : (v == 0 ? 1 : 2)];
    }
  }
  EXPECT_GT(counts[0], 0);
  EXPECT_GT(counts[1], 0);
  // Nothing new: the next update rewrites nothing.
  costmap.updateMap(0, 0, 0);
  EXPECT_TRUE(costmap.lastUpdateWindow().empty());
}

TEST(StaticLayerTest, RejectsRotatedAndEmptyMaps) {
  StaticLayer layer;
  io::OccupancyMap map;
  EXPECT_FALSE(layer.setMap(map));
  map.width = map.height = 2;
  map.data.assign(4, 0);
  map.origin_yaw = 0.3;
  const Status s = layer.setMap(map);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("yaw"), std::string::npos);
  EXPECT_FALSE(layer.hasMap());
}

TEST(StaticLayerTest, RollingWindowCopiesTheMapUnderIt) {
  io::OccupancyMap map;
  map.width = map.height = 100;  // 5 m x 5 m from (0, 0)
  map.resolution = 0.05;
  map.data.assign(10000, 0);
  map.at(60, 50) = 100;  // world (3.025, 2.525)
  CostmapOptions o;
  o.resolution = 0.05;
  o.width = o.height = 2.0;
  o.rolling_window = true;
  LayeredCostmap costmap(o);
  auto layer = std::make_shared<StaticLayer>();
  ASSERT_TRUE(layer->setMap(map));
  costmap.addLayer(layer);
  costmap.updateMap(2.5, 2.5, 0.0);
  EXPECT_EQ(costmap.costmap().sizeX(), 40);  // not resized to the map
  int i = 0, j = 0;
  ASSERT_TRUE(costmap.costmap().worldToMap(3.025, 2.525, i, j));
  EXPECT_EQ(costmap.costmap().getCost(i, j), kLethalObstacle);
  ASSERT_TRUE(costmap.costmap().worldToMap(3.075, 2.525, i, j));
  EXPECT_EQ(costmap.costmap().getCost(i, j), kFreeSpace);
}

TEST(StaticLayerTest, LiveMapPercentagesAsTheSavedMapWouldBe) {
  // A live map's percentages (what MapImage and OccupancyGrid::toPercent give), around the
  // thresholds of a map_server save: occupied from round(65) up, free up to round(25).
  io::OccupancyMap percent;
  percent.width = 7;
  percent.height = 1;
  percent.resolution = 0.05;
  percent.data = {95, 65, 64, 26, 25, 3, -1};
  const io::OccupancyMap map = trinaryMap(percent);
  EXPECT_EQ(map.width, 7);
  EXPECT_EQ(map.resolution, 0.05);
  const std::vector<int8_t> want = {100, 100, -1, -1, 0, 0, -1};
  EXPECT_EQ(map.data, want);
  StaticLayer layer;
  ASSERT_TRUE(layer.setMap(map));
  EXPECT_EQ(layer.grid()->getCost(0, 0), kLethalObstacle);
  EXPECT_EQ(layer.grid()->getCost(4, 0), kFreeSpace);
  EXPECT_EQ(layer.grid()->getCost(2, 0), kNoInformation);
  EXPECT_EQ(layer.grid()->getCost(6, 0), kNoInformation);
}

}  // namespace
}  // namespace lidarmap::costmap
