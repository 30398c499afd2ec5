// A pinned static map in the session (SessionOptions::static_map, setStaticMap), the costmap of a
// map alone, and the export of the costmap layers a viewer holds.

#include <gtest/gtest.h>

#include <filesystem>

#include "costmap/costmap_file.h"
#include "session/costmap_export.h"
#include "session/mapping_session.h"
#include "session/recording_player.h"
#include "testing/sim_recording.h"
#include "testing/temp_dir.h"

namespace lidarmap::session {
namespace {

using std::chrono::milliseconds;

// A 60 x 40 map of 5 cm cells at (-1, -1): free, with a wall along row 20 and unknown corners.
io::OccupancyMap smallMap() {
  io::OccupancyMap m;
  m.width = 60;
  m.height = 40;
  m.resolution = 0.05;
  m.origin_x = -1.0;
  m.origin_y = -1.0;
  m.data.assign(60 * 40, 0);
  for (int x = 5; x < 55; ++x) m.at(x, 20) = 100;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) m.at(x, y) = -1;
  return m;
}

void expectStaticEquals(const CostImage& image, const io::OccupancyMap& map) {
  ASSERT_EQ(image.width, map.width);
  ASSERT_EQ(image.height, map.height);
  EXPECT_DOUBLE_EQ(image.origin_x, map.origin_x);
  EXPECT_DOUBLE_EQ(image.origin_y, map.origin_y);
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      const int8_t v = map.at(x, y);
      const uint8_t want = v < 0 ? 255 : v >= 100 ? 254 : 0;
      ASSERT_EQ(image.at(x, y), want) << x << "," << y;
    }
}

TEST(StaticMap, CostmapOfAMapAlone) {
  const io::OccupancyMap map = smallMap();
  const auto c = costmapForStaticMap(costmap::labRobotCostmapParams(), map);
  ASSERT_TRUE(c.ok()) << c.error();
  expectStaticEquals(*(*c)->layer(CostLayer::kStatic), map);
  // The master inflates the wall: cells next to it cost more than free, far ones are free.
  const CostImage& master = *(*c)->layer(CostLayer::kMaster);
  EXPECT_EQ(master.at(30, 20), 254);
  EXPECT_GT(master.at(30, 21), 0);
  EXPECT_EQ(master.at(30, 35), 0);
  io::OccupancyMap rotated = map;
  rotated.origin_yaw = 0.3;
  EXPECT_FALSE(costmapForStaticMap(costmap::labRobotCostmapParams(), rotated).ok());
}

TEST(StaticMap, ExportWritesEveryLayerAndReadsBack) {
  const auto c = costmapForStaticMap(costmap::labRobotCostmapParams(), smallMap());
  ASSERT_TRUE(c.ok());
  testing::TempDir dir;
  const std::string out = dir.file("layers");
  ASSERT_TRUE(exportCostmapImages(**c, out));
  for (const char* name : {"static", "obstacle", "inflation", "master"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + name + ".png")) << name;
    const auto back = costmap::loadCostmap(out + "/" + name + ".yaml");
    ASSERT_TRUE(back.ok()) << back.error();
    const auto& image = *(*c)->layers[static_cast<std::size_t>(
        std::string(name) == "static"      ? CostLayer::kStatic
        : std::string(name) == "obstacle"  ? CostLayer::kObstacle
        : std::string(name) == "inflation" ? CostLayer::kInflation
                                           : CostLayer::kMaster)];
    EXPECT_EQ(back->cells(), image.costs) << name;
  }
  EXPECT_FALSE(exportCostmapImages(CostmapImages{}, dir.file("none")).ok());
  EXPECT_FALSE(exportCostmapImages(**c, "/proc/no-such-place/layers").ok());
}

TEST(StaticMap, SessionKeepsThePinnedMapInsteadOfTheLiveOne) {
  const auto rec = testing::labRecording(6.0);
  const auto map = std::make_shared<const io::OccupancyMap>(smallMap());
  SessionOptions o;
  o.publish_interval = milliseconds(0);
  o.costmap_interval = milliseconds(0);
  o.static_map = map;
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), o);
  ASSERT_TRUE(session.start());
  for (int i = 0; i < 100000 && !session.finished(); ++i) session.step(milliseconds(50));
  const auto snap = session.snapshot();
  ASSERT_TRUE(snap->costmap && snap->costmap->layer(CostLayer::kStatic));
  ASSERT_TRUE(snap->map);
  EXPECT_NE(snap->map->width, map->width);  // the live map is another grid
  expectStaticEquals(*snap->costmap->layer(CostLayer::kStatic), *map);
  EXPECT_EQ(snap->costmap->layer(CostLayer::kMaster)->width, map->width);
}

TEST(StaticMap, SetStaticMapSwitchesAndSwitchesBack) {
  const auto rec = testing::labRecording(8.0);
  SessionOptions o;
  o.publish_interval = milliseconds(0);
  o.costmap_interval = milliseconds(0);
  MappingSession session(std::make_unique<RecordingPlayer>(rec, 0.0), o);
  ASSERT_TRUE(session.start());
  for (int i = 0; i < 150; ++i) session.step(milliseconds(50));
  ASSERT_TRUE(session.snapshot()->costmap);
  const int live_width = session.snapshot()->costmap->layer(CostLayer::kStatic)->width;
  const auto map = std::make_shared<const io::OccupancyMap>(smallMap());
  ASSERT_TRUE(session.setStaticMap(map));
  for (int i = 0; i < 20; ++i) session.step(milliseconds(50));
  expectStaticEquals(*session.snapshot()->costmap->layer(CostLayer::kStatic), *map);
  io::OccupancyMap rotated = *map;
  rotated.origin_yaw = 1.0;
  EXPECT_FALSE(session.setStaticMap(std::make_shared<const io::OccupancyMap>(rotated)));
  EXPECT_EQ(session.staticMap(), map);  // unchanged
  ASSERT_TRUE(session.setStaticMap(nullptr));
  for (int i = 0; i < 100 && !session.finished(); ++i) session.step(milliseconds(50));
  EXPECT_NE(session.snapshot()->costmap->layer(CostLayer::kStatic)->width, map->width);
  EXPECT_GE(session.snapshot()->costmap->layer(CostLayer::kStatic)->width, live_width);
}

}  // namespace
}  // namespace lidarmap::session
