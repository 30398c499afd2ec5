#include "measure/measurement.h"

#include <gtest/gtest.h>

#include <ostream>
#include <string>

#include <cmath>
#include <random>

namespace lidarmap::measure {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Measurement, DistanceAndPolylineLengths) {
  EXPECT_DOUBLE_EQ(distance({0, 0}, {3, 4}), 5.0);
  EXPECT_DOUBLE_EQ(polylineLength({{0, 0}, {3, 4}, {3, 10}, {0, 10}}), 5.0 + 6.0 + 3.0);
  const auto v = evaluate({MeasurementKind::kDistance, {{-4, 0}, {4, 0}}}, {});
  ASSERT_TRUE(v.ok()) << v.error();
  EXPECT_DOUBLE_EQ(v->value, 8.0);
}

TEST(Measurement, AnglesBetweenSegments) {
  EXPECT_NEAR(angleAt({1, 0}, {0, 0}, {0, 1}), kPi / 2, 1e-12);
  EXPECT_NEAR(angleAt({0, 1}, {0, 0}, {1, 0}), kPi / 2, 1e-12);  // unsigned
  EXPECT_NEAR(angleAt({2, 0}, {1, 0}, {0, 0}), kPi, 1e-12);      // straight on
  EXPECT_NEAR(angleAt({5, 0}, {0, 0}, {1, std::sqrt(3.0)}), kPi / 3, 1e-12);
  EXPECT_NEAR(angleAt({1, 1e-9}, {0, 0}, {1, 0}), 1e-9, 1e-15);  // atan2 stays accurate near 0
  const auto v = evaluate({MeasurementKind::kAngle, {{3, 2}, {2, 2}, {2, 5}}}, {});
  ASSERT_TRUE(v.ok());
  EXPECT_NEAR(v->value, kPi / 2, 1e-12);
}

TEST(Measurement, PointSigmaFollowsTheStatedFormula) {
  UncertaintyModel m;
  EXPECT_NEAR(m.pointSigma(), std::sqrt(0.05 * 0.05 / 12 + 0.012 * 0.012 + 0.03 * 0.03 / 3), 1e-15);
  m.resolution = 0.1;
  m.sensor_sigma = 0;
  m.systematic_limit = 0;
  EXPECT_NEAR(m.pointSigma(), 0.1 / std::sqrt(12.0), 1e-15);
  const auto v = evaluate({MeasurementKind::kDistance, {{0, 0}, {1, 0}}}, m);
  ASSERT_TRUE(v.ok());
  EXPECT_NEAR(v->sigma, std::sqrt(2.0) * 0.1 / std::sqrt(12.0), 1e-15);
  EXPECT_NEAR(v->expanded, 2.0 * v->sigma, 1e-15);
}

TEST(Measurement, PolylineSigmaIgnoresStraightInteriorPoints) {
  const double s = 0.02;
  // A straight line through an interior point: only the ends count (first order).
  EXPECT_NEAR(polylineSigma({{0, 0}, {1, 0}, {2, 0}}, {s, s, s}), std::sqrt(2.0) * s, 1e-15);
  // A hairpin: the turning point counts twice.
  EXPECT_NEAR(polylineSigma({{0, 0}, {1, 0}, {0, 0}}, {s, s, s}), std::sqrt(6.0) * s, 1e-15);
}

TEST(Measurement, RejectsBadInput) {
  EXPECT_FALSE(evaluate({MeasurementKind::kDistance, {{0, 0}}}, {}).ok());
  EXPECT_FALSE(evaluate({MeasurementKind::kDistance, {{0, 0}, {1, 0}, {2, 0}}}, {}).ok());
  EXPECT_FALSE(evaluate({MeasurementKind::kAngle, {{0, 0}, {1, 0}}}, {}).ok());
  EXPECT_FALSE(evaluate({MeasurementKind::kPolyline, {{0, 0}}}, {}).ok());
  const auto zero_arm = evaluate({MeasurementKind::kAngle, {{1, 0}, {1, 0}, {0, 3}}}, {});
  ASSERT_FALSE(zero_arm.ok());
  EXPECT_NE(zero_arm.error().find("zero length"), std::string::npos);
  EXPECT_FALSE(evaluate({MeasurementKind::kDistance, {{0, NAN}, {1, 0}}}, {}).ok());
  UncertaintyModel bad;
  bad.resolution = 0;
  const auto r = evaluate({MeasurementKind::kDistance, {{0, 0}, {1, 0}}}, bad);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("resolution"), std::string::npos);
  EXPECT_TRUE(evaluate({MeasurementKind::kPolyline, {{0, 0}, {1, 0}, {1, 1}, {2, 2}}}, {}).ok());
}

// The propagated sigma against the spread of the value when every point is disturbed the way
// the model says: uniform within a cell, the sensor's normal error, a uniform systematic error,
// each on both axes.
class MonteCarlo : public ::testing::TestWithParam<Measurement> {};

}  // namespace

// How gtest (and CTest's test names) print a measurement: its kind and points.
void PrintTo(const Measurement& m, std::ostream* os) {
  *os << kindName(m.kind);
  for (const MapPoint& p : m.points) *os << " (" << p.x << "," << p.y << ")";
}

namespace {

TEST_P(MonteCarlo, PropagatedSigmaMatchesTheSpread) {
  const Measurement m = GetParam();
  const UncertaintyModel model;
  const auto expected = evaluate(m, model);
  ASSERT_TRUE(expected.ok()) << expected.error();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> cell(-model.resolution / 2, model.resolution / 2);
  std::normal_distribution<double> sensor(0.0, model.sensor_sigma);
  std::uniform_real_distribution<double> systematic(-model.systematic_limit,
                                                    model.systematic_limit);
  const int n = 40000;
  double sum = 0, sum2 = 0;
  for (int k = 0; k < n; ++k) {
    Measurement d = m;
    for (MapPoint& p : d.points) {
      p.x += cell(rng) + sensor(rng) + systematic(rng);
      p.y += cell(rng) + sensor(rng) + systematic(rng);
    }
    const auto v = evaluate(d, model);
    ASSERT_TRUE(v.ok());
    sum += v->value;
    sum2 += v->value * v->value;
  }
  const double mean = sum / n;
  const double spread = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  // 40000 samples estimate a sigma to about 0.4 %; first-order propagation adds a little more.
  EXPECT_NEAR(spread, expected->sigma, 0.03 * expected->sigma)
      << kindName(m.kind) << ": Monte Carlo " << spread << ", propagated " << expected->sigma;
  EXPECT_NEAR(mean, expected->value, 0.1 * expected->sigma);
}

INSTANTIATE_TEST_SUITE_P(
    Kinds, MonteCarlo,
    ::testing::Values(Measurement{MeasurementKind::kDistance, {{-4.0, 0.3}, {3.9, -0.2}}},
                      Measurement{MeasurementKind::kDistance, {{0.0, 0.0}, {0.8, 0.6}}},
                      Measurement{MeasurementKind::kPolyline, {{0, 0}, {2, 0}, {2, 3}, {-1, 4}}},
                      Measurement{MeasurementKind::kAngle, {{3, 0}, {0, 0}, {0, 2}}},
                      Measurement{MeasurementKind::kAngle, {{2, 0.5}, {0, 0}, {-1.5, 1.5}}}),
    // Stable test names (the default prints the parameter's bytes, pointers included).
    [](const ::testing::TestParamInfo<Measurement>& info) {
      return std::string(kindName(info.param.kind)) + "_" + std::to_string(info.index);
    });

}  // namespace
}  // namespace lidarmap::measure
