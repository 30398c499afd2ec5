#include "costmap/bounded_distance.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace lidarmap::costmap {
namespace {

// Brute force over every source cell.
int32_t bruteForce(const std::vector<uint8_t>& cells, int w, int h, int x, int y, int max_d) {
  int64_t best = BoundedDistance::kFar;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      if (cells[static_cast<std::size_t>(j * w + i)] == 254) {
        best = std::min<int64_t>(best, (i - x) * (i - x) + (j - y) * (j - y));
      }
  return best <= int64_t{max_d} * max_d ? static_cast<int32_t>(best) : BoundedDistance::kFar;
}

TEST(CostmapBoundedDistanceTest, ExactAgainstBruteForce) {
  std::mt19937 rng(7);
  std::array<bool, 256> is_source{};
  is_source[254] = true;
  BoundedDistance field;
  for (int trial = 0; trial < 6; ++trial) {
    const int w = 37 + trial * 5, h = 29 + trial * 3;
    std::vector<uint8_t> cells(static_cast<std::size_t>(w * h), 0);
    const int n = 3 + trial * 4;
    for (int k = 0; k < n; ++k) cells[rng() % cells.size()] = 254;
    if (trial == 5) {
      for (int i = 0; i < w; ++i) cells[static_cast<std::size_t>(10 * w + i)] = 254;  // a wall
    }
    const int max_d = 3 + trial * 2;
    const int x0 = 4, y0 = 3, xn = w - 6, yn = h - 2;
    int rows = 0;
    field.compute(cells.data(), static_cast<std::size_t>(w), w, h, is_source, max_d, x0, y0, xn, yn,
                  [&](int y, const int32_t* d2) {
                    EXPECT_EQ(y, y0 + rows);
                    ++rows;
                    for (int x = x0; x < xn; ++x) {
                      ASSERT_EQ(d2[x - x0], bruteForce(cells, w, h, x, y, max_d))
                          << "trial " << trial << " cell " << x << "," << y;
                    }
                  });
    EXPECT_EQ(rows, yn - y0);
  }
}

TEST(CostmapBoundedDistanceTest, NoSources) {
  std::vector<uint8_t> cells(100, 0);
  std::array<bool, 256> is_source{};
  is_source[254] = true;
  BoundedDistance field;
  int rows = 0;
  const std::size_t n = field.compute(cells.data(), 10, 10, 10, is_source, 4, 0, 0, 10, 10,
                                      [&](int, const int32_t* d2) {
                                        ++rows;
                                        for (int x = 0; x < 10; ++x)
                                          EXPECT_EQ(d2[x], BoundedDistance::kFar);
                                      });
  EXPECT_EQ(n, 0u);
  EXPECT_EQ(rows, 10);
}

}  // namespace
}  // namespace lidarmap::costmap
