#include "costmap/costmap_2d.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace lidarmap::costmap {
namespace {

TEST(Costmap2DTest, WorldAndMapCoordinates) {
  Costmap2D c(40, 20, 0.05, -1.0, -0.5);
  EXPECT_EQ(c.sizeX(), 40);
  EXPECT_EQ(c.sizeY(), 20);
  EXPECT_DOUBLE_EQ(c.sizeInMetersX(), 2.0);
  double wx = 0, wy = 0;
  c.mapToWorld(0, 0, wx, wy);
  EXPECT_DOUBLE_EQ(wx, -0.975);
  EXPECT_DOUBLE_EQ(wy, -0.475);
  int mx = -1, my = -1;
  ASSERT_TRUE(c.worldToMap(0.0, 0.0, mx, my));
  EXPECT_EQ(mx, 20);
  EXPECT_EQ(my, 10);
  EXPECT_FALSE(c.worldToMap(-1.01, 0.0, mx, my));
  EXPECT_FALSE(c.worldToMap(1.0, 0.0, mx, my));  // the far edge is outside
  c.worldToMapNoBounds(-1.07, 0.0, mx, my);
  EXPECT_EQ(mx, -2);  // floor, not truncation
  c.worldToMapEnforceBounds(5.0, -5.0, mx, my);
  EXPECT_EQ(mx, 39);
  EXPECT_EQ(my, 0);
  EXPECT_EQ(c.cellDistance(0.57), 12);  // ceil(11.4), as costmap_2d
  EXPECT_EQ(c.cellDistance(0.5), 10);
}

TEST(Costmap2DTest, ResetWindowAndDefault) {
  Costmap2D c(10, 10, 0.1, 0.0, 0.0, kNoInformation);
  EXPECT_EQ(c.getCost(3, 3), kNoInformation);
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i) c.setCost(i, j, kLethalObstacle);
  c.setDefaultValue(kFreeSpace);
  c.resetMap(2, 3, 5, 4);  // [2, 5) x [3, 4)
  for (int j = 0; j < 10; ++j) {
    for (int i = 0; i < 10; ++i) {
      const bool inside = i >= 2 && i < 5 && j == 3;
      EXPECT_EQ(c.getCost(i, j), inside ? kFreeSpace : kLethalObstacle) << i << "," << j;
    }
  }
  c.resetMap(-5, -5, 100, 100);  // clipped
  EXPECT_EQ(std::count(c.cells().begin(), c.cells().end(), kFreeSpace), 100);
}

TEST(Costmap2DTest, UpdateOriginKeepsCellsInPlace) {
  Costmap2D c(20, 20, 0.1, 0.0, 0.0, kNoInformation);
  c.setCost(10, 12, kLethalObstacle);  // world (1.05, 1.25)
  c.updateOrigin(0.53, -0.21);         // snapped to (0.5, -0.3)
  EXPECT_DOUBLE_EQ(c.originX(), 0.5);
  EXPECT_NEAR(c.originY(), -0.3, 1e-12);
  int mx = 0, my = 0;
  ASSERT_TRUE(c.worldToMap(1.05, 1.25, mx, my));
  EXPECT_EQ(mx, 5);
  EXPECT_EQ(my, 15);
  EXPECT_EQ(c.getCost(mx, my), kLethalObstacle);
  EXPECT_EQ(std::count(c.cells().begin(), c.cells().end(), kLethalObstacle), 1);
  // The cells that came in on the right and at the bottom take the default.
  EXPECT_EQ(c.getCost(19, 19), kNoInformation);
  EXPECT_EQ(c.getCost(0, 0), kNoInformation);
  c.updateOrigin(100.0, 100.0);  // nothing overlaps
  EXPECT_EQ(std::count(c.cells().begin(), c.cells().end(), kNoInformation), 400);
}

TEST(Costmap2DTest, WindowCopies) {
  Costmap2D c(10, 8, 0.5, 1.0, 2.0);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 10; ++i) c.setCost(i, j, static_cast<uint8_t>(10 * j + i));
  const Costmap2D w = c.window(2, 3, 6, 5);
  EXPECT_EQ(w.sizeX(), 4);
  EXPECT_EQ(w.sizeY(), 2);
  EXPECT_DOUBLE_EQ(w.originX(), 2.0);
  EXPECT_DOUBLE_EQ(w.originY(), 3.5);
  EXPECT_EQ(w.getCost(0, 0), 32);
  EXPECT_EQ(w.getCost(3, 1), 45);

  Costmap2D d;
  ASSERT_TRUE(d.copyCostmapWindow(c, 2.0, 3.5, 2.0, 1.0));
  EXPECT_TRUE(d.sameGeometry(w));
  EXPECT_EQ(d.cells(), w.cells());
  EXPECT_FALSE(d.copyCostmapWindow(c, 0.0, 0.0, 1.0, 1.0));  // starts outside
}

TEST(Costmap2DTest, ConvexPolygonFill) {
  Costmap2D c(20, 20, 0.1, 0.0, 0.0);
  // A 0.6 m x 0.4 m rectangle with corners in cells (5, 5) and (10, 8).
  ASSERT_TRUE(c.setConvexPolygonCost({{0.55, 0.55}, {1.05, 0.55}, {1.05, 0.85}, {0.55, 0.85}},
                                     kLethalObstacle));
  for (int j = 0; j < 20; ++j) {
    for (int i = 0; i < 20; ++i) {
      const bool inside = i >= 5 && i <= 10 && j >= 5 && j <= 8;
      EXPECT_EQ(c.getCost(i, j), inside ? kLethalObstacle : kFreeSpace) << i << "," << j;
    }
  }
  EXPECT_FALSE(c.setConvexPolygonCost({{0, 0}, {1, 1}}, kLethalObstacle));
  // Partly outside: only the cells inside are set.
  Costmap2D e(10, 10, 0.1, 0.0, 0.0);
  ASSERT_TRUE(e.setConvexPolygonCost({{-0.5, -0.5}, {0.25, -0.5}, {0.25, 0.25}, {-0.5, 0.25}},
                                     kLethalObstacle));
  EXPECT_EQ(std::count(e.cells().begin(), e.cells().end(), kLethalObstacle), 9);
}

}  // namespace
}  // namespace lidarmap::costmap
