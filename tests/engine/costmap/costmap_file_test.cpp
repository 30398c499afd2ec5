#include "costmap/costmap_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "costmap/costmap_params.h"
#include "io/map_file.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace lidarmap::costmap {
namespace {

TEST(CostmapFileTest, EveryRawValueSurvives) {
  lidarmap::testing::TempDir dir;
  Costmap2D c(32, 8, 0.05, -1.25, 2.5);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 32; ++i) c.setCost(i, j, static_cast<uint8_t>(32 * j + i));  // 0..255
  ASSERT_TRUE(saveCostmap(c, dir.file("master.yaml")));
  const std::string yaml = lidarmap::testing::readFile(dir.file("master.yaml"));
  EXPECT_NE(yaml.find("image: master.pgm"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("mode: raw"), std::string::npos) << yaml;
  auto back = loadCostmap(dir.file("master.yaml"));
  ASSERT_TRUE(back) << back.error();
  EXPECT_TRUE(back->sameGeometry(c));
  EXPECT_EQ(back->cells(), c.cells());
  // The image's top row is the costmap's last row, as map_server expects.
  const cv::Mat img = cv::imread(dir.file("master.pgm"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(img.type(), CV_8UC1);
  EXPECT_EQ(img.at<uint8_t>(0, 3), c.getCost(3, 7));
  // map_server's reader sees the values 0..100 as they are (raw mode); the rest as unknown.
  auto as_map = io::loadMap(dir.file("master.yaml"));
  ASSERT_TRUE(as_map) << as_map.error();
  EXPECT_EQ(as_map->map.at(5, 2), 69);
  EXPECT_EQ(as_map->map.at(31, 7), -1);
  // No temporary files are left.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 2);
}

TEST(CostmapFileTest, LoadErrorsNameTheProblem) {
  lidarmap::testing::TempDir dir;
  // A trinary map file is not a costmap.
  auto r = loadCostmap(lidarmap::testing::testDataPath("maps/tiny_20x10.yaml"));
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("mode"), std::string::npos) << r.error();
  EXPECT_FALSE(loadCostmap(dir.file("missing.yaml")));
  EXPECT_FALSE(saveCostmap(Costmap2D(2, 2, 0.1, 0, 0), dir.file("costmap.pgm")));
}

TEST(CostmapFileTest, ColourScheme) {
  EXPECT_EQ(costColour(kFreeSpace).a, 0);           // transparent
  EXPECT_EQ(costColour(kFreeSpace, false).r, 255);  // or white
  const Rgba lethal = costColour(kLethalObstacle), inscribed = costColour(253);
  EXPECT_EQ(lethal.r, 255);
  EXPECT_EQ(lethal.g, 0);
  EXPECT_EQ(lethal.b, 255);
  EXPECT_EQ(inscribed.g, 255);
  EXPECT_EQ(inscribed.b, 255);
  EXPECT_EQ(costColour(kNoInformation).a, 255);
  EXPECT_LT(costColour(10).r, costColour(200).r);  // blue to red
  EXPECT_GT(costColour(10).b, costColour(200).b);
}

TEST(CostmapFileTest, ExportsEveryLayer) {
  lidarmap::testing::TempDir dir;
  CostmapParams p;
  p.costmap.robot_radius = 0.1;
  p.costmap.footprint_padding = 0.0;
  // Without it the obstacle layer's all-free grid would turn the unknown cells free under the
  // maximum rule, as in costmap_2d.
  p.costmap.track_unknown_space = true;
  auto costmap = buildLayeredCostmap(p);
  io::OccupancyMap map;
  map.width = 40;
  map.height = 30;
  map.resolution = 0.05;
  map.data.assign(1200, 0);
  map.at(10, 10) = 100;
  map.at(0, 29) = -1;
  auto* st = dynamic_cast<StaticLayer*>(costmap->layer("static"));
  ASSERT_NE(st, nullptr);
  ASSERT_TRUE(st->setMap(map));
  costmap->updateMap(0.5, 0.5, 0.0);
  const std::string out = dir.path() + "/costmap";
  ASSERT_TRUE(exportCostmapLayers(*costmap, out));
  for (const char* name : {"master", "static", "obstacle", "inflation"}) {
    const std::string base = out + "/" + name;
    auto back = loadCostmap(base + ".yaml");
    ASSERT_TRUE(back) << back.error();
    const Costmap2D* original =
        std::string(name) == "master" ? &costmap->costmap() : costmap->layer(name)->grid();
    EXPECT_EQ(back->cells(), original->cells()) << name;
    const cv::Mat png = cv::imread(base + ".png", cv::IMREAD_UNCHANGED);
    ASSERT_EQ(png.type(), CV_8UC4) << name;
    EXPECT_EQ(png.cols, 40);
  }
  auto master = loadCostmap(out + "/master.yaml");
  EXPECT_EQ(master->getCost(10, 10), kLethalObstacle);
  EXPECT_EQ(master->getCost(12, 10), kInscribedInflatedObstacle);
  EXPECT_EQ(master->getCost(0, 29), kNoInformation);
  EXPECT_EQ(master->getCost(14, 10), 92);  // 0.2 m: 252 exp(-10 * 0.1)
}

}  // namespace
}  // namespace lidarmap::costmap
