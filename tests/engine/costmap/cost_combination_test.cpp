#include "costmap/cost_combination.h"

#include <gtest/gtest.h>

#include <vector>

namespace lidarmap::costmap {
namespace {

// Master and layer cells, side by side: every pair of {0, 100, 253, 255}.
struct Pairs {
  Costmap2D master{16, 1, 0.1, 0.0, 0.0};
  Costmap2D layer{16, 1, 0.1, 0.0, 0.0};
  Pairs() {
    const uint8_t v[4] = {0, 100, 253, 255};
    for (int k = 0; k < 16; ++k) {
      master.setCost(k, 0, v[k / 4]);
      layer.setCost(k, 0, v[k % 4]);
    }
  }
  std::vector<uint8_t> run(CombinationMethod m) {
    combine(m, master, layer, 0, 0, 16, 1);
    return master.cells();
  }
};

TEST(CostmapCombinationTest, NamedPolicies) {
  // Rows: master 0, 100, 253, 255; columns: layer 0, 100, 253, 255.
  EXPECT_EQ(
      Pairs().run(CombinationMethod::kOverwrite),
      (std::vector<uint8_t>{0, 100, 253, 0, 0, 100, 253, 100, 0, 100, 253, 253, 0, 100, 253, 255}));
  EXPECT_EQ(Pairs().run(CombinationMethod::kTrueOverwrite),
            (std::vector<uint8_t>{0, 100, 253, 255, 0, 100, 253, 255, 0, 100, 253, 255, 0, 100, 253,
                                  255}));
  EXPECT_EQ(Pairs().run(CombinationMethod::kMaximum),
            (std::vector<uint8_t>{0, 100, 253, 0, 100, 100, 253, 100, 253, 253, 253, 253, 0, 100,
                                  253, 255}));
  EXPECT_EQ(Pairs().run(CombinationMethod::kMaxWithoutUnknownOverwrite),
            (std::vector<uint8_t>{0, 100, 253, 0, 100, 100, 253, 100, 253, 253, 253, 253, 255, 255,
                                  255, 255}));
  EXPECT_EQ(Pairs().run(CombinationMethod::kAddition),
            (std::vector<uint8_t>{0, 100, 252, 0, 100, 200, 252, 100, 252, 252, 252, 253, 0, 100,
                                  253, 255}));
}

TEST(CostmapCombinationTest, OnlyInsideTheWindow) {
  Costmap2D master(5, 5, 0.1, 0.0, 0.0);
  Costmap2D layer(5, 5, 0.1, 0.0, 0.0, kLethalObstacle);
  updateWithMax(master, layer, 1, 2, 3, 4);
  int lethal = 0;
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) {
      const bool in = i >= 1 && i < 3 && j >= 2 && j < 4;
      EXPECT_EQ(master.getCost(i, j), in ? kLethalObstacle : kFreeSpace);
      lethal += in;
    }
  EXPECT_EQ(lethal, 4);
}

TEST(CostmapCombinationTest, Names) {
  EXPECT_EQ(parseCombinationMethod("0"), CombinationMethod::kOverwrite);
  EXPECT_EQ(parseCombinationMethod("1"), CombinationMethod::kMaximum);
  EXPECT_EQ(parseCombinationMethod("2"), CombinationMethod::kMaxWithoutUnknownOverwrite);
  EXPECT_EQ(parseCombinationMethod(formatCombinationMethod(CombinationMethod::kAddition)),
            CombinationMethod::kAddition);
  EXPECT_FALSE(parseCombinationMethod("3"));
}

}  // namespace
}  // namespace lidarmap::costmap
