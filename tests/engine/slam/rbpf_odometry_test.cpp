#include "slam/rbpf_odometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "sim/simulated_scanner.h"

namespace lidarmap::slam {
namespace {

TEST(RbpfOdometry, ParsesTheSourceNames) {
  EXPECT_EQ(parseRbpfOdometrySource("auto"), RbpfOdometrySource::kAuto);
  EXPECT_EQ(parseRbpfOdometrySource("wheel"), RbpfOdometrySource::kWheel);
  EXPECT_EQ(parseRbpfOdometrySource("laser"), RbpfOdometrySource::kLaser);
  EXPECT_EQ(parseRbpfOdometrySource("laser+wheel"), RbpfOdometrySource::kLaserOnWheel);
  EXPECT_EQ(parseRbpfOdometrySource("wheel+laser"), RbpfOdometrySource::kWheelLaser);
  EXPECT_EQ(parseRbpfOdometrySource("wheel+hector"), RbpfOdometrySource::kWheelHector);
  EXPECT_FALSE(parseRbpfOdometrySource("gps"));
  EXPECT_FALSE(parseRbpfOdometrySource(""));
}

TEST(RbpfOdometry, EachSourceUsesWhatItSays) {
  // 10 s of the lab tour; wheels that report only half of every increment (a bad calibration).
  sim::SimOptions so;
  so.odometry = {0.0, 0.0, 0.0};
  sim::SimulatedScanner sc(sim::World::builtin("lab"), sim::RobotPath::builtinFor("lab"), so);
  const sim::BeamGeometry g;
  RbpfOdometry wheel(RbpfOdometrySource::kWheel), laser(RbpfOdometrySource::kLaser),
      both(RbpfOdometrySource::kLaserOnWheel), automatic(RbpfOdometrySource::kAuto),
      tracked(RbpfOdometrySource::kWheelHector), icp(RbpfOdometrySource::kWheelLaser);
  EXPECT_EQ(automatic.describe(), "laser");
  EXPECT_EQ(wheel.laser(), nullptr);
  EXPECT_EQ(tracked.laser(), nullptr);
  Pose2D half, last_truth, w, l, b, a, t, i;
  std::optional<Pose2D> a_local, t_local, i_local;
  sim::SimulatedScan first;
  for (uint64_t k = 0; k <= 500; ++k) {
    const sim::SimulatedScan s = sc.scan(k, g);
    if (k == 0) {
      first = s;
      half = s.truth;
    } else {
      const Pose2D d = last_truth.inverse().compose(s.truth);
      half = half.compose({0.5 * d.x, 0.5 * d.y, 0.5 * d.theta});
    }
    last_truth = s.truth;
    w = wheel.process(s.scan, half);
    l = laser.process(s.scan, half);
    b = both.process(s.scan, half);
    a = automatic.process(s.scan, half);
    a_local = automatic.localPose();
    t = tracked.process(s.scan, half);
    t_local = tracked.localPose();
    i = icp.process(s.scan, half);
    i_local = icp.localPose();
    EXPECT_FALSE(wheel.localPose() || laser.localPose() || both.localPose());
  }
  const Pose2D truth = first.truth.inverse().compose(last_truth);  // laser odometry's frame
  ASSERT_GT(std::hypot(truth.x, truth.y), 1.5);
  // kWheel is the wheel pose itself; the scan matchers follow the scans, not the half-length
  // increments. wheel+hector (auto's choice on wheels) and wheel+laser give the wheel pose as the
  // motion and the tracker's as the local pose; the tracker's increments are the scans' (the
  // half-length wheels' differ from them by 0.4 m over the 10 s, scan by scan by 8 mm at most:
  // within the local gate).
  EXPECT_EQ(w.x, half.x);
  EXPECT_EQ(w.y, half.y);
  for (const Pose2D& p : {l, b}) {
    EXPECT_LT(std::hypot(p.x - truth.x, p.y - truth.y), 0.05) << p.x << " " << p.y;
  }
  for (const Pose2D& p : {a, t, i}) {
    EXPECT_EQ(p.x, half.x);
    EXPECT_EQ(p.theta, half.theta);
  }
  for (const std::optional<Pose2D>& p : {a_local, t_local, i_local}) {
    ASSERT_TRUE(p);
    EXPECT_LT(std::hypot(p->x - truth.x, p->y - truth.y), 0.05) << p->x << " " << p->y;
  }
  EXPECT_EQ(a_local->x, t_local->x);
  EXPECT_EQ(a_local->theta, t_local->theta);
  EXPECT_NE(t_local->x, i_local->x);  // two different trackers
  EXPECT_EQ(tracked.wheelFallbacks(), 0u);
  EXPECT_EQ(automatic.describe(), "wheel+hector");
  EXPECT_EQ(tracked.describe(), "wheel+hector");
  EXPECT_EQ(icp.describe(), "wheel+laser");
  EXPECT_EQ(both.describe(), "laser+wheel");
  EXPECT_EQ(laser.describe(), "laser");
  EXPECT_EQ(wheel.describe(), "wheel");
  // The wheel prior reached the matcher: its result differs from the matcher alone.
  EXPECT_NE(b.x, l.x);
  EXPECT_EQ(both.wheelFallbacks(), 0u);  // half-length increments are within the gate at 50 Hz
  // A scan the matcher cannot use (no returns): the wheels' increment carries the pose.
  LaserScan blank = sc.scan(501, g).scan;
  std::fill(blank.ranges.begin(), blank.ranges.end(), 0.0f);
  const Pose2D wheel_step{0.03, 0.01, 0.02};
  const Pose2D next = both.process(blank, half.compose(wheel_step));
  EXPECT_EQ(both.wheelFallbacks(), 1u);
  const Pose2D moved = b.inverse().compose(next);
  EXPECT_NEAR(moved.x, wheel_step.x, 1e-9);
  EXPECT_NEAR(moved.y, wheel_step.y, 1e-9);
  EXPECT_NEAR(moved.theta, wheel_step.theta, 1e-9);
}

}  // namespace
}  // namespace lidarmap::slam
