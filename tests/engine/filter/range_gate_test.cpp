#include "filter/range_gate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace lidarmap::filter {
namespace {

TEST(RangeGateTest, ClearsReadingsOutsideTheBand) {
  const float inf = std::numeric_limits<float>::infinity();
  LaserScan s;
  s.range_min = 0.0f;
  s.range_max = 100.0f;
  s.ranges = {0.0f, 0.3f, 0.5f, 1.0f, 19.99f, 20.0f, 20.01f, 50.0f, inf, std::nanf(""), -1.0f};
  const RangeGate gate(RangeGateOptions{});  // 0.5..20 m
  EXPECT_EQ(gate.apply(s), 6u);  // 0.3, 20.01, 50, inf, NaN, -1; the 0 was no return already
  EXPECT_EQ(s.ranges, (std::vector<float>{0.0f, 0.0f, 0.5f, 1.0f, 19.99f, 20.0f, 0.0f, 0.0f, 0.0f,
                                          0.0f, 0.0f}));
  EXPECT_EQ(s.range_min, 0.5f);
  EXPECT_EQ(s.range_max, 20.0f);
  EXPECT_EQ(s.validCount(), 4u);
  EXPECT_EQ(gate.apply(s), 0u);  // idempotent
}

TEST(RangeGateTest, NeverWidensTheScansOwnLimits) {
  LaserScan s;
  s.range_min = 1.0f;
  s.range_max = 8.0f;
  s.ranges = {0.7f, 1.0f, 5.0f, 8.0f, 9.0f, 15.0f};
  RangeGateOptions o;
  o.min_range = 0.5;
  o.max_range = 10.0;
  EXPECT_EQ(RangeGate(o).apply(s), 3u);
  EXPECT_EQ(s.ranges, (std::vector<float>{0.0f, 1.0f, 5.0f, 8.0f, 0.0f, 0.0f}));
  EXPECT_EQ(s.range_min, 1.0f);
  EXPECT_EQ(s.range_max, 8.0f);

  LaserScan t;
  t.range_min = 0.01f;
  t.range_max = 80.0f;  // a CARMEN scan
  t.ranges = {0.2f, 0.6f, 30.0f, 79.0f};
  o.min_range = 0.25;
  o.max_range = 30.0;
  EXPECT_EQ(RangeGate(o).apply(t), 2u);
  EXPECT_EQ(t.ranges, (std::vector<float>{0.0f, 0.6f, 30.0f, 0.0f}));
  EXPECT_EQ(t.range_min, 0.25f);
  EXPECT_EQ(t.range_max, 30.0f);
}

TEST(RangeGateTest, RejectsBadOptions) {
  EXPECT_TRUE(RangeGate::validate(RangeGateOptions{}).ok());
  RangeGateOptions o;
  o.min_range = -0.1;
  EXPECT_FALSE(RangeGate::validate(o).ok());
  o.min_range = 5.0;
  o.max_range = 5.0;
  const Status s = RangeGate::validate(o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("max_range"), std::string::npos) << s.error();
  o.max_range = std::nan("");
  EXPECT_THROW(RangeGate{o}, std::invalid_argument);
}

}  // namespace
}  // namespace lidarmap::filter
