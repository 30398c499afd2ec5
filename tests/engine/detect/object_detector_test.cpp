#include "detect/object_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "detect/min_detectable_size.h"
#include "engine/detect/detect_test_scans.h"
#include "sim/simulated_scanner.h"

namespace lidarmap::detect {
namespace {

using testing::kHalfDegree;
using testing::makeScan;
using testing::scanOf;
using testing::wallAhead;

LaserScan simScan(const sim::World& world, const sim::SimOptions& o, uint64_t index = 0) {
  sim::SimulatedScanner scanner(world, sim::RobotPath::stationary({}), o);
  return scanner.scan(index, sim::BeamGeometry{}).scan;
}

sim::SimOptions noiseless() {
  sim::SimOptions o;
  o.noise = sim::NoiseModel::none();
  return o;
}

TEST(DetectorTest, WallIsALine) {
  const LaserScan scan =
      scanOf(161, -M_PI / 4.5, kHalfDegree, [](double a) { return wallAhead(2.0, a); });
  const std::vector<DetectedObject> objects = ObjectDetector().detect(scan);
  ASSERT_EQ(objects.size(), 1u);
  const DetectedObject& wall = objects[0];
  EXPECT_EQ(wall.shape, ObjectShape::kLine);
  EXPECT_NEAR(wall.centre.x(), 2.0, 1e-5);
  EXPECT_NEAR(wall.centre.y(), 0.0, 1e-5);
  EXPECT_NEAR(wall.diameter, 2.0 * 2.0 * std::tan(M_PI / 4.5), 1e-4);
  EXPECT_NEAR(wall.extent, wall.diameter, 1e-4);
  EXPECT_EQ(wall.points, 161u);
}

TEST(DetectorTest, TableLegInFrontOfAWall) {
  // A 40 mm leg 1.5 m ahead, a wall 3 m ahead: the leg comes out on its own, round, centred.
  sim::World world;
  world.addSegment({3.0, -5.0, 3.0, 5.0});
  world.addCircle({1.5, 0.1, 0.02});
  const std::vector<DetectedObject> objects = ObjectDetector().detect(simScan(world, noiseless()));
  ASSERT_EQ(objects.size(), 3u);  // wall, leg, wall
  EXPECT_EQ(objects[0].shape, ObjectShape::kLine);
  EXPECT_EQ(objects[2].shape, ObjectShape::kLine);
  const DetectedObject& leg = objects[1];
  EXPECT_EQ(leg.shape, ObjectShape::kRound);
  EXPECT_GE(leg.points, 2u);  // 1.53° wide, 0.5° step: 3 beams, 2 at some phases
  EXPECT_NEAR(leg.centre.x(), 1.5, 0.01);
  EXPECT_NEAR(leg.centre.y(), 0.1, 0.01);
  EXPECT_GT(leg.diameter, 0.02);
  EXPECT_LT(leg.diameter, 0.08);
}

TEST(DetectorTest, SinglePointLegUsesTheAssumedRadiusAndBeamSpacing) {
  // One beam on something at 9 m, the wall at 12 m.
  std::vector<float> ranges(21, 12.0f);
  ranges[10] = 9.0f;
  const LaserScan scan = makeScan(ranges, -10.0 * kHalfDegree);
  const std::vector<DetectedObject> objects = ObjectDetector().detect(scan);
  ASSERT_EQ(objects.size(), 3u);
  const DetectedObject& leg = objects[1];
  EXPECT_TRUE(leg.single_point);
  EXPECT_EQ(leg.shape, ObjectShape::kRound);
  EXPECT_FALSE(leg.centre_from_circle);
  EXPECT_DOUBLE_EQ(leg.extent, 0.0);
  // Diameter: one beam spacing at 9 m, which is D_min there (to float precision of the step).
  EXPECT_NEAR(leg.diameter, minDetectableSizeAtRange(9.0, kHalfDegree), 1e-5);
  // Centre: the point pushed back by π/4 of the assumed 20 mm radius.
  EXPECT_NEAR(leg.centre.x(), 9.0 + 0.25 * M_PI * 0.02, 1e-5);
  EXPECT_NEAR(leg.centre.y(), 0.0, 1e-5);
}

TEST(DetectorTest, PillarIsRoundFromTheCircleFit) {
  // A 0.3 m pillar at 2 m: many beams, the circle fit is sane and gives centre and diameter.
  sim::World world;
  world.addCircle({2.0, -0.4, 0.15});
  const std::vector<DetectedObject> objects = ObjectDetector().detect(simScan(world, noiseless()));
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_EQ(objects[0].shape, ObjectShape::kRound);
  EXPECT_TRUE(objects[0].centre_from_circle);
  EXPECT_NEAR(objects[0].centre.x(), 2.0, 1e-3);
  EXPECT_NEAR(objects[0].centre.y(), -0.4, 1e-3);
  EXPECT_NEAR(objects[0].diameter, 0.30, 2e-3);
}

TEST(DetectorTest, LabTableLegsAreFoundWithNoise) {
  // The lab world from the middle of the room: most legs within 4 m are seen as round objects
  // within 5 cm of a table leg.
  const sim::World lab = sim::World::builtin("lab");
  sim::SimOptions o;
  o.seed = 3;
  sim::SimulatedScanner scanner(lab, sim::RobotPath::stationary({3.0, 0.9, 0.0}), o);
  const sim::SimulatedScan s = scanner.scan(0, sim::BeamGeometry{});
  const std::vector<DetectedObject> objects = ObjectDetector().detect(s.scan);
  int round_near_leg = 0;
  for (const DetectedObject& obj : objects) {
    if (obj.shape != ObjectShape::kRound) continue;
    double x = 0, y = 0;
    s.truth.transformPoint(obj.centre.x(), obj.centre.y(), x, y);
    for (const sim::Circle& c : lab.circles()) {
      if (std::hypot(x - c.cx, y - c.cy) < 0.05) {
        ++round_near_leg;
        break;
      }
    }
  }
  EXPECT_GE(round_near_leg, 8);
}

TEST(DetectorTest, OptionsAreValidated) {
  ObjectDetectorOptions o;
  EXPECT_TRUE(ObjectDetector::validate(o).ok());
  o.segmenter.lambda = -1.0;
  EXPECT_NE(ObjectDetector::validate(o).error().find("segmenter: lambda"), std::string::npos);
  EXPECT_THROW(ObjectDetector{o}, std::invalid_argument);
  o = {};
  o.assumed_radius = 0.0;
  EXPECT_NE(ObjectDetector::validate(o).error().find("assumed_radius"), std::string::npos);
  o = {};
  o.circle_max_radius = 0.001;
  EXPECT_NE(ObjectDetector::validate(o).error().find("circle_max_radius"), std::string::npos);
  o = {};
  o.line_min_points = 1;
  EXPECT_NE(ObjectDetector::validate(o).error().find("line_min_points"), std::string::npos);
}

TEST(DetectorTest, ShapeNames) {
  EXPECT_STREQ(shapeName(ObjectShape::kRound), "round");
  EXPECT_STREQ(shapeName(ObjectShape::kLine), "line");
  EXPECT_STREQ(shapeName(ObjectShape::kUnknown), "unknown");
}

}  // namespace
}  // namespace lidarmap::detect
