#include "costmap/raytrace.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace lidarmap::costmap {
namespace {

using Cells = std::vector<std::pair<int, int>>;

TEST(CostmapRaytraceTest, BresenhamLine) {
  Cells cells;
  bresenhamLine(0, 0, 5, 2, [&](int x, int y) {
    cells.push_back({x, y});
    return true;
  });
  EXPECT_EQ(cells, (Cells{{0, 0}, {1, 0}, {2, 1}, {3, 1}, {4, 2}, {5, 2}}));
  cells.clear();
  bresenhamLine(3, 3, 3, 3, [&](int x, int y) {
    cells.push_back({x, y});
    return true;
  });
  EXPECT_EQ(cells, (Cells{{3, 3}}));
}

TEST(CostmapRaytraceTest, TraverseSegmentVisitsEveryCrossedCell) {
  Cells cells;
  traverseSegment(0.5, 0.5, 3.5, 1.5, [&](int x, int y) {
    cells.push_back({x, y});
    return true;
  });
  EXPECT_EQ(cells, (Cells{{0, 0}, {1, 0}, {1, 1}, {2, 1}, {3, 1}}));
  // Random segments: the visited cells are 4-connected, end in the end point's cell and
  // include every cell that dense sampling of the segment finds.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int trial = 0; trial < 500; ++trial) {
    const double x0 = u(rng), y0 = u(rng), x1 = u(rng), y1 = u(rng);
    std::set<std::pair<int, int>> visited;
    std::pair<int, int> last{0, 0};
    bool first = true;
    traverseSegment(x0, y0, x1, y1, [&](int x, int y) {
      if (!first) {
        EXPECT_EQ(std::abs(x - last.first) + std::abs(y - last.second), 1);
      }
      first = false;
      last = {x, y};
      visited.insert({x, y});
      return true;
    });
    EXPECT_EQ(last,
              std::make_pair(static_cast<int>(std::floor(x1)), static_cast<int>(std::floor(y1))));
    for (int k = 0; k <= 4000; ++k) {
      const double t = k / 4000.0;
      const std::pair<int, int> c{static_cast<int>(std::floor(x0 + t * (x1 - x0))),
                                  static_cast<int>(std::floor(y0 + t * (y1 - y0)))};
      ASSERT_TRUE(visited.count(c))
          << "trial " << trial << " misses " << c.first << "," << c.second;
    }
  }
}

}  // namespace
}  // namespace lidarmap::costmap
