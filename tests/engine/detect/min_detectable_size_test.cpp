#include "detect/min_detectable_size.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lidarmap::detect {
namespace {

constexpr double kHalfDegree = M_PI / 360.0;
constexpr double kQuarterDegree = M_PI / 720.0;

// The thesis' example (section 4.3.2): r1 = 2003 mm, r2 = 1997 mm, α = 0.5° gives 18.45 mm.
// The formula gives 18.4558 mm: the thesis' figure is the same value cut to two decimals.
TEST(MinDetectableSizeTest, ThesisExampleIs18_45Millimetres) {
  const double d = minDetectableSize(2.003, 1.997, kHalfDegree);
  EXPECT_NEAR(d, 0.01845, 0.00005);
  EXPECT_NEAR(d, 0.0184558, 1e-7);
  // The law of cosines as the thesis writes it agrees with the stable form used.
  const double direct =
      std::sqrt(2.003 * 2.003 + 1.997 * 1.997 - 2.0 * 2.003 * 1.997 * std::cos(kHalfDegree));
  EXPECT_NEAR(d, direct, 1e-12);
  // Symmetric in the ranges and in the sign of the angle.
  EXPECT_DOUBLE_EQ(minDetectableSize(1.997, 2.003, -kHalfDegree), d);
}

// The thesis' 40 mm table leg at R' = 4300 mm: with r1 = r2 = 4.3 m the formula gives
// 2·4.3·sin(0.25°) = 37.52 mm (the thesis prints 37.8 mm, which r1 = r2 would need 4.33 m for),
// below 40 mm either way: at 0.5° the leg is resolvable at 4.3 m. At 0.25° D_min halves.
TEST(MinDetectableSizeTest, TableLegAt4_3MetresIsResolvable) {
  const double half = minDetectableSizeAtRange(4.3, kHalfDegree);
  EXPECT_NEAR(half, 2.0 * 4.3 * std::sin(0.5 * kHalfDegree), 1e-12);
  EXPECT_NEAR(half, 0.037524, 1e-6);
  EXPECT_LT(half, 0.040);
  EXPECT_LT(std::abs(half - 0.0378), 0.0005);  // within half a millimetre of the thesis' figure

  const double quarter = minDetectableSizeAtRange(4.3, kQuarterDegree);
  EXPECT_NEAR(quarter, 0.018762, 1e-6);
  EXPECT_LT(quarter, half);
}

TEST(MinDetectableSizeTest, MaxResolvableRangeIsTheInverse) {
  EXPECT_NEAR(maxResolvableRange(0.040, kHalfDegree), 4.5837, 1e-4);
  EXPECT_NEAR(maxResolvableRange(0.040, kQuarterDegree), 9.1673, 1e-4);
  for (double r : {0.5, 4.3, 12.0}) {
    EXPECT_NEAR(maxResolvableRange(minDetectableSizeAtRange(r, kHalfDegree), kHalfDegree), r,
                1e-12);
  }
}

TEST(MinDetectableSizeTest, EqualRangesAndZeroAngle) {
  EXPECT_DOUBLE_EQ(minDetectableSize(3.0, 3.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(minDetectableSize(3.0, 2.5, 0.0), 0.5);  // same beam: the range difference
  EXPECT_NEAR(minDetectableSize(1.0, 1.0, M_PI / 3.0), 1.0, 1e-15);  // equilateral triangle
}

}  // namespace
}  // namespace lidarmap::detect
