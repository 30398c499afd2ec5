#include "detect/object_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "detect/object_detector.h"
#include "sim/simulated_scanner.h"

namespace lidarmap::detect {
namespace {

constexpr double kPeriod = 0.02;  // s, 50 Hz

// A round 40 mm detection at (x, y) in the map frame, seen from `sensor`, with Gaussian centre
// noise of `sigma` (m).
DetectedObject legAt(const Pose2D& sensor, double x, double y, std::mt19937_64& rng,
                     double sigma = 0.01) {
  std::normal_distribution<double> gauss(0.0, sigma);
  double sx = 0.0, sy = 0.0;
  sensor.inverse().transformPoint(x + gauss(rng), y + gauss(rng), sx, sy);
  DetectedObject o;
  o.shape = ObjectShape::kRound;
  o.centre = {sx, sy};
  o.diameter = 0.04;
  o.points = 2;
  return o;
}

TEST(ObjectTrackerTest, StaticObjectStaysStatic) {
  ObjectTracker tracker;
  std::mt19937_64 rng(1);
  const Pose2D sensor{0.5, -0.2, 0.3};
  for (int k = 0; k <= 100; ++k) {  // 2 s
    const double t = k * kPeriod;
    tracker.update(t, sensor, {legAt(sensor, 3.0, 1.0, rng)});
    ASSERT_EQ(tracker.tracks().size(), 1u) << "scan " << k;
    const Track& track = tracker.tracks()[0];
    EXPECT_EQ(track.id, 1u);
    EXPECT_NE(track.motion, MotionState::kMoving) << "scan " << k;
    if (t < 1.0 - 1e-6) {
      EXPECT_EQ(track.motion, MotionState::kUndecided) << "scan " << k;
    }
  }
  const Track& track = tracker.tracks()[0];
  EXPECT_EQ(track.motion, MotionState::kStatic);
  EXPECT_FALSE(track.has_moved);
  EXPECT_TRUE(track.confirmed);
  EXPECT_EQ(track.hits, 101);
  // The fit over the velocity window: 1 cm noise down to about 5 mm at its end.
  EXPECT_NEAR(track.position.x(), 3.0, 0.015);
  EXPECT_NEAR(track.position.y(), 1.0, 0.015);
  EXPECT_LT(track.velocity.norm(), 0.1);  // 1 cm noise over 0.3 s: a few cm/s
  EXPECT_LT(track.displacement, 0.1);
  EXPECT_NEAR(track.diameter, 0.04, 1e-12);
}

TEST(ObjectTrackerTest, ObjectMovingHalfAMetreInOneSecondIsMoving) {
  ObjectTracker tracker;
  std::mt19937_64 rng(2);
  const Pose2D sensor{};
  bool ever_moving = false;
  for (int k = 0; k <= 50; ++k) {  // 1 s at 0.5 m/s along x
    const double t = k * kPeriod;
    tracker.update(t, sensor, {legAt(sensor, 2.0 + 0.5 * t, 0.5, rng)});
    ASSERT_EQ(tracker.tracks().size(), 1u) << "scan " << k;
    ever_moving |= tracker.tracks()[0].motion == MotionState::kMoving;
  }
  EXPECT_TRUE(ever_moving);
  const Track& track = tracker.tracks()[0];
  EXPECT_EQ(track.motion, MotionState::kMoving);
  EXPECT_TRUE(track.has_moved);
  EXPECT_NEAR(track.velocity.x(), 0.5, 0.05);
  EXPECT_NEAR(track.velocity.y(), 0.0, 0.05);
  EXPECT_NEAR(track.position.x(), 2.5, 0.02);
  EXPECT_GT(track.displacement, 0.4);
}

TEST(ObjectTrackerTest, SensorMotionIsNotObjectMotion) {
  // The robot drives 0.4 m/s and turns 0.3 rad/s; the leg stands still in the map but moves in
  // the sensor frame.
  ObjectTracker tracker;
  std::mt19937_64 rng(3);
  for (int k = 0; k <= 100; ++k) {
    const double t = k * kPeriod;
    const Pose2D sensor{0.4 * t, 0.0, 0.3 * t};
    tracker.update(t, sensor, {legAt(sensor, 3.0, -1.0, rng)});
  }
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].motion, MotionState::kStatic);
  EXPECT_NEAR(tracker.tracks()[0].position.x(), 3.0, 0.015);
  EXPECT_NEAR(tracker.tracks()[0].position.y(), -1.0, 0.015);
}

TEST(ObjectTrackerTest, TracksOnOccupiedMapCellsAreStatic) {
  // The static map has a block at x > 5 m. The visible middle of a piece of it slides 0.5 m in
  // 1 s (as it does when the robot drives past): on the map, so static. A leg doing the same
  // elsewhere is moving.
  ObjectTracker tracker;
  tracker.setStaticMap([](double x, double) { return x > 5.0; });
  std::mt19937_64 rng(4);
  const Pose2D sensor{};
  for (int k = 0; k <= 50; ++k) {
    const double t = k * kPeriod;
    tracker.update(t, sensor,
                   {legAt(sensor, 6.0 + 0.5 * t, 0.5, rng),     // on the map
                    legAt(sensor, 1.0 + 0.5 * t, -1.0, rng)});  // free space
  }
  ASSERT_EQ(tracker.tracks().size(), 2u);
  const Track& in_map = tracker.tracks()[0];
  const Track& mover = tracker.tracks()[1];
  ASSERT_GT(in_map.position.x(), 5.0);
  EXPECT_TRUE(in_map.in_static_map);
  EXPECT_EQ(in_map.motion, MotionState::kStatic);
  EXPECT_GT(in_map.displacement, 0.4);
  EXPECT_FALSE(mover.in_static_map);
  EXPECT_EQ(mover.motion, MotionState::kMoving);

  // Without the map both move.
  tracker.setStaticMap({});
  tracker.update(51 * kPeriod, sensor, {legAt(sensor, 6.0 + 0.5 * 51 * kPeriod, 0.5, rng)});
  EXPECT_FALSE(tracker.tracks()[0].in_static_map);
  EXPECT_EQ(tracker.tracks()[0].motion, MotionState::kMoving);
}

TEST(ObjectTrackerTest, TwoObjectsKeepTheirIdsAndLostTracksAreDropped) {
  ObjectTrackerOptions o;
  o.max_unseen_time = 0.3;
  ObjectTracker tracker(o);
  std::mt19937_64 rng(5);
  const Pose2D sensor{};
  for (int k = 0; k < 30; ++k) {
    tracker.update(k * kPeriod, sensor,
                   {legAt(sensor, 2.0, 0.0, rng), legAt(sensor, 2.0, 0.5, rng)});
  }
  ASSERT_EQ(tracker.tracks().size(), 2u);
  EXPECT_EQ(tracker.tracks()[0].id, 1u);
  EXPECT_EQ(tracker.tracks()[1].id, 2u);
  const double y1 = tracker.tracks()[0].position.y();
  // The second object goes out of sight: its track lives 0.3 s, then goes.
  int k = 30;
  for (; k < 45; ++k) tracker.update(k * kPeriod, sensor, {legAt(sensor, 2.0, y1, rng)});
  EXPECT_EQ(tracker.tracks().size(), 2u);  // 0.3 s unseen at scan 44
  tracker.update(k++ * kPeriod, sensor, {legAt(sensor, 2.0, y1, rng)});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].id, 1u);
  // It comes back: a new track.
  tracker.update(k * kPeriod, sensor, {legAt(sensor, 2.0, y1, rng), legAt(sensor, 2.0, 0.5, rng)});
  ASSERT_EQ(tracker.tracks().size(), 2u);
  EXPECT_EQ(tracker.tracks()[1].id, 3u);
  EXPECT_EQ(tracker.tracks()[1].motion, MotionState::kUndecided);
  EXPECT_FALSE(tracker.tracks()[1].confirmed);
}

TEST(ObjectTrackerTest, LinesAndLargeObjectsAreNotTrackedByDefault) {
  DetectedObject wall;
  wall.shape = ObjectShape::kLine;
  wall.centre = {2.0, 0.0};
  wall.diameter = 0.5;
  DetectedObject big;
  big.shape = ObjectShape::kUnknown;
  big.centre = {3.0, 0.0};
  big.diameter = 1.5;
  ObjectTracker tracker;
  tracker.update(0.0, {}, {wall, big});
  EXPECT_TRUE(tracker.tracks().empty());
  ObjectTrackerOptions o;
  o.track_lines = true;
  ObjectTracker with_lines(o);
  with_lines.update(0.0, {}, {wall, big});
  EXPECT_EQ(with_lines.tracks().size(), 1u);
}

TEST(ObjectTrackerTest, StampGoingBackResets) {
  ObjectTracker tracker;
  std::mt19937_64 rng(6);
  tracker.update(5.0, {}, {legAt({}, 2.0, 0.0, rng)});
  tracker.update(5.02, {}, {legAt({}, 2.0, 0.0, rng)});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].hits, 2);
  tracker.update(0.0, {}, {legAt({}, 2.0, 0.0, rng)});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].hits, 1);
}

TEST(ObjectTrackerTest, OptionsAreValidated) {
  ObjectTrackerOptions o;
  EXPECT_TRUE(ObjectTracker::validate(o).ok());
  o.gate = 0.0;
  EXPECT_NE(ObjectTracker::validate(o).error().find("gate"), std::string::npos);
  EXPECT_THROW(ObjectTracker{o}, std::invalid_argument);
  o = {};
  o.motion_window = -1.0;
  EXPECT_NE(ObjectTracker::validate(o).error().find("motion_window"), std::string::npos);
  o = {};
  o.confirm_hits = 0;
  EXPECT_NE(ObjectTracker::validate(o).error().find("confirm_hits"), std::string::npos);
  o = {};
  o.velocity_window = 2.0;  // longer than motion_window
  EXPECT_NE(ObjectTracker::validate(o).error().find("velocity_window"), std::string::npos);
  EXPECT_STREQ(motionName(MotionState::kMoving), "moving");
}

// End to end in the simulated lab: the robot stands still while two people walk; after 3 s the
// tracks on table legs are static and a track on a person's leg is moving.
TEST(ObjectTrackerTest, SimulatedLabPeopleMoveTableLegsStandStill) {
  const sim::World lab = sim::World::builtin("lab");
  sim::SimOptions so;
  so.people = 2;
  so.seed = 7;
  sim::SimulatedScanner scanner(lab, sim::RobotPath::stationary({3.0, 0.9, 0.0}), so);
  const ObjectDetector detector;
  ObjectTracker tracker;
  sim::SimulatedScan s;
  for (uint64_t k = 0; k <= 150; ++k) {
    s = scanner.scan(k, sim::BeamGeometry{});
    tracker.update(s.scan.stamp, s.truth, detector.detect(s.scan));
  }
  ASSERT_FALSE(s.people.empty());
  int legs_static = 0, legs_moving = 0, people_moving = 0;
  for (const Track& t : tracker.tracks()) {
    if (!t.confirmed) continue;
    bool on_leg = false, on_person = false;
    for (const sim::Circle& c : lab.circles()) {
      on_leg |= std::hypot(t.position.x() - c.cx, t.position.y() - c.cy) < 0.1;
    }
    for (const sim::Circle& c : s.people) {
      on_person |= std::hypot(t.last_measurement.x() - c.cx, t.last_measurement.y() - c.cy) < 0.2;
    }
    if (on_leg && t.motion == MotionState::kStatic) ++legs_static;
    if (on_leg && t.motion == MotionState::kMoving) ++legs_moving;
    if (on_person && t.motion == MotionState::kMoving) ++people_moving;
  }
  EXPECT_GE(legs_static, 8);
  EXPECT_EQ(legs_moving, 0);
  EXPECT_GE(people_moving, 1);
}

}  // namespace
}  // namespace lidarmap::detect
