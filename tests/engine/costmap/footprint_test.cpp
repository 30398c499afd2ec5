#include "costmap/footprint.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lidarmap::costmap {
namespace {

TEST(FootprintTest, LabRobotRadii) {
  const Footprint f = Footprint::labRobot();
  EXPECT_FALSE(f.isCircle());
  ASSERT_EQ(f.polygon().size(), 4u);
  EXPECT_DOUBLE_EQ(f.inscribedRadius(), 0.19);
  EXPECT_DOUBLE_EQ(f.circumscribedRadius(), std::hypot(0.31, 0.19));
  // Padding grows every side (costmap_2d's padFootprint).
  const Footprint p = Footprint::labRobot(0.01);
  EXPECT_NEAR(p.inscribedRadius(), 0.20, 1e-12);
  EXPECT_NEAR(p.circumscribedRadius(), std::hypot(0.32, 0.20), 1e-12);
  EXPECT_NEAR(p.polygon()[0].x, 0.32, 1e-12);
  EXPECT_NEAR(p.polygon()[1].y, -0.20, 1e-12);
}

TEST(FootprintTest, CircleFromRadius) {
  const Footprint f = Footprint::fromRadius(0.46, 0.01);
  EXPECT_TRUE(f.isCircle());
  EXPECT_DOUBLE_EQ(f.inscribedRadius(), 0.47);
  EXPECT_DOUBLE_EQ(f.circumscribedRadius(), 0.47);
  EXPECT_EQ(f.polygon().size(), 16u);
  // The clearing polygon circumscribes the circle.
  for (const Point2D& q : f.polygon()) EXPECT_GE(std::hypot(q.x, q.y), 0.47);
  const Footprint d;
  EXPECT_DOUBLE_EQ(d.inscribedRadius(), 0.46);  // costmap_2d's robot_radius default
}

TEST(FootprintTest, Transformed) {
  const Footprint f = Footprint::labRobot();
  const auto t = f.transformed({1.0, 2.0, M_PI / 2});
  EXPECT_NEAR(t[0].x, 1.0 - 0.19, 1e-12);  // (0.31, 0.19) rotated by 90 deg
  EXPECT_NEAR(t[0].y, 2.0 + 0.31, 1e-12);
}

TEST(FootprintTest, ParseString) {
  auto p = parseFootprintString("[[0.31, 0.19], [0.31,-0.19],[-0.31, -0.19], [ -0.31 , 0.19 ]]");
  ASSERT_TRUE(p) << p.error();
  ASSERT_EQ(p->size(), 4u);
  EXPECT_DOUBLE_EQ((*p)[2].x, -0.31);
  EXPECT_DOUBLE_EQ((*p)[3].y, 0.19);
  EXPECT_FALSE(parseFootprintString("[]"));
  EXPECT_FALSE(parseFootprintString("[[1, 2], [3, 4]]"));
  auto bad = parseFootprintString("[[1, 2], [3 4], [5, 6]]");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().find("','"), std::string::npos) << bad.error();
  EXPECT_FALSE(parseFootprintString("[[1, 2], [3, 4], [5, 6]] x"));
  EXPECT_FALSE(Footprint::fromPolygon({{0, 0}, {1, 1}}));
}

}  // namespace
}  // namespace lidarmap::costmap
