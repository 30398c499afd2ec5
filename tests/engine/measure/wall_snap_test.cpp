#include "measure/wall_snap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace lidarmap::measure {
namespace {

// A 10 x 8 grid of 0.1 m cells with its origin at (-0.5, -0.4): free everywhere, a wall along
// column 7 (rows 1..6), one weak cell (50 %) at (2, 2) and unknown cells at (3, 5) and (4, 5).
struct SmallGrid {
  std::vector<int8_t> cells = std::vector<int8_t>(10 * 8, 0);
  SmallGrid() {
    for (int y = 1; y <= 6; ++y) cells[y * 10 + 7] = 100;
    cells[2 * 10 + 2] = 50;
    cells[5 * 10 + 3] = -1;
    cells[5 * 10 + 4] = -1;
  }
  GridView view() const { return {10, 8, 0.1, -0.5, -0.4, cells.data()}; }
  // The centre of cell (x, y).
  static MapPoint centre(int x, int y) { return {-0.5 + (x + 0.5) * 0.1, -0.4 + (y + 0.5) * 0.1}; }
};

TEST(WallSnap, TakesTheNearestOccupiedCellCentre) {
  SmallGrid g;
  // Next to the wall at row 3: the wall cell in that row.
  const MapPoint near = {SmallGrid::centre(5, 3).x + 0.03, SmallGrid::centre(5, 3).y + 0.01};
  const auto s = snapToWall(g.view(), near, {0.3, 65});
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->x, SmallGrid::centre(7, 3).x, 1e-12);
  EXPECT_NEAR(s->y, SmallGrid::centre(7, 3).y, 1e-12);
  // Beyond the wall's end (row 7 and up is free): the wall's last cell, diagonally.
  const auto end = snapToWall(g.view(), SmallGrid::centre(8, 7), {0.3, 65});
  ASSERT_TRUE(end);
  EXPECT_NEAR(end->x, SmallGrid::centre(7, 6).x, 1e-12);
  EXPECT_NEAR(end->y, SmallGrid::centre(7, 6).y, 1e-12);
}

TEST(WallSnap, RespectsRadiusThresholdAndUnknown) {
  SmallGrid g;
  // 0.4 m from the wall: nothing within 0.3 m, the wall within 0.45 m.
  const MapPoint far = SmallGrid::centre(3, 3);
  EXPECT_FALSE(snapToWall(g.view(), far, {0.3, 65}));
  EXPECT_TRUE(snapToWall(g.view(), far, {0.45, 65}));
  // The 50 % cell is a wall only with a threshold at or below 50.
  const MapPoint by_weak = SmallGrid::centre(2, 3);
  EXPECT_FALSE(snapToWall(g.view(), by_weak, {0.15, 65}));
  const auto weak = snapToWall(g.view(), by_weak, {0.15, 50});
  ASSERT_TRUE(weak);
  EXPECT_NEAR(weak->y, SmallGrid::centre(2, 2).y, 1e-12);
  EXPECT_FALSE(snapToWall(g.view(), SmallGrid::centre(3, 5), {0.05, 65}));
  // Unknown cells are never walls, even with a threshold that makes free cells walls.
  const auto any = snapToWall(g.view(), SmallGrid::centre(3, 5), {0.12, 0});
  ASSERT_TRUE(any);
  EXPECT_FALSE(std::abs(any->x - SmallGrid::centre(3, 5).x) < 1e-9 &&
               std::abs(any->y - SmallGrid::centre(3, 5).y) < 1e-9);
  EXPECT_FALSE(std::abs(any->x - SmallGrid::centre(4, 5).x) < 1e-9 &&
               std::abs(any->y - SmallGrid::centre(4, 5).y) < 1e-9);
}

TEST(WallSnap, TiesAndEdges) {
  std::vector<int8_t> cells(3 * 3, 0);
  cells[0 * 3 + 1] = 100;  // (1, 0)
  cells[2 * 3 + 1] = 100;  // (1, 2)
  const GridView v{3, 3, 1.0, 0.0, 0.0, cells.data()};
  // The centre cell is equally far from both: the lower row wins.
  const auto s = snapToWall(v, {1.5, 1.5}, {1.0, 65});
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->y, 0.5);
  // Outside the grid but within reach of its edge.
  const auto out = snapToWall(v, {1.5, -0.7}, {1.5, 65});
  ASSERT_TRUE(out);
  EXPECT_DOUBLE_EQ(out->x, 1.5);
  EXPECT_FALSE(snapToWall(v, {50, 50}, {1.0, 65}));
  EXPECT_FALSE(snapToWall(GridView{}, {0, 0}, {1.0, 65}));
}

}  // namespace
}  // namespace lidarmap::measure
