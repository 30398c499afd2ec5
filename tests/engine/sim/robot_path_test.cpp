#include "sim/robot_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "sim/world.h"

namespace lidarmap::sim {
namespace {

void expectPose(const Pose2D& p, double x, double y, double theta, double tol = 1e-9) {
  EXPECT_NEAR(p.x, x, tol);
  EXPECT_NEAR(p.y, y, tol);
  EXPECT_NEAR(normalizeAngle(p.theta - theta), 0.0, tol) << "theta " << p.theta;
}

TEST(RobotPathTest, DrivesStraightAndTurnsInPlace) {
  // 2 m at 0.5 m/s, a quarter turn at 1 rad/s, 2 m.
  const RobotPath path({{0, 0}, {2, 0}, {2, 2}}, 0.5, 1.0);
  const double turn = M_PI / 2.0;
  EXPECT_NEAR(path.duration(), 4.0 + turn + 4.0, 1e-12);
  expectPose(path.poseAt(0.0), 0, 0, 0);
  expectPose(path.poseAt(2.0), 1, 0, 0);
  expectPose(path.poseAt(4.0), 2, 0, 0);
  expectPose(path.poseAt(4.0 + turn / 2.0), 2, 0, M_PI / 4.0);
  expectPose(path.poseAt(4.0 + turn), 2, 0, M_PI / 2.0);
  expectPose(path.poseAt(4.0 + turn + 1.0), 2, 0.5, M_PI / 2.0);
  expectPose(path.poseAt(path.duration()), 2, 2, M_PI / 2.0);
  // Clamped at both ends.
  expectPose(path.poseAt(-5.0), 0, 0, 0);
  expectPose(path.poseAt(1e9), 2, 2, M_PI / 2.0);
  EXPECT_FALSE(path.empty());
}

TEST(RobotPathTest, InitialHeadingTurnsFirstTheShortWay) {
  // Facing -y, the first waypoint is along +x: a quarter turn counter-clockwise.
  const RobotPath path({{1, 1}, {3, 1}}, 0.4, 0.5, false, -M_PI / 2.0);
  EXPECT_NEAR(path.duration(), (M_PI / 2.0) / 0.5 + 2.0 / 0.4, 1e-12);
  expectPose(path.poseAt(0.0), 1, 1, -M_PI / 2.0);
  expectPose(path.poseAt(M_PI / 2.0), 1, 1, -M_PI / 4.0);
  expectPose(path.poseAt(path.duration()), 3, 1, 0);
  // A turn across +-pi: from 170 deg to -170 deg is 20 deg, not 340.
  const RobotPath wrap({{0, 0}, {-1, -0.17632698070846498}}, 0.4, 1.0, false, 170.0 * M_PI / 180.0);
  EXPECT_NEAR(wrap.poseAt(0.0).theta, 170.0 * M_PI / 180.0, 1e-12);
  const double first_drive = std::hypot(1.0, 0.17632698070846498) / 0.4;
  EXPECT_NEAR(wrap.duration(), 20.0 * M_PI / 180.0 + first_drive, 1e-9);
  expectPose(wrap.poseAt(10.0 * M_PI / 180.0), 0, 0, M_PI);
}

TEST(RobotPathTest, LoopDrivesBackToTheStart) {
  const RobotPath path({{0, 0}, {1, 0}, {1, 1}}, 1.0, 1.0, true);
  // 1 m, a quarter turn, 1 m, a 135 deg turn (from 90 deg to face (0, 0) at -135 deg), sqrt 2.
  EXPECT_NEAR(path.duration(), 1.0 + M_PI / 2.0 + 1.0 + 3.0 * M_PI / 4.0 + std::sqrt(2.0), 1e-12);
  const Pose2D end = path.poseAt(path.duration());
  expectPose(end, 0, 0, -3.0 * M_PI / 4.0);
}

TEST(RobotPathTest, StationaryAndEmptyPaths) {
  const RobotPath still = RobotPath::stationary({1.5, -2.0, 0.3});
  EXPECT_EQ(still.duration(), 0.0);
  EXPECT_FALSE(still.empty());
  expectPose(still.poseAt(0.0), 1.5, -2.0, 0.3);
  expectPose(still.poseAt(100.0), 1.5, -2.0, 0.3);
  const RobotPath one({{4, 5}}, 0.4, 0.8, false, 1.0);
  expectPose(one.poseAt(3.0), 4, 5, 1.0);
  EXPECT_EQ(one.duration(), 0.0);
  const RobotPath none;
  EXPECT_TRUE(none.empty());
  expectPose(none.poseAt(1.0), 0, 0, 0);
  // Repeated waypoints add nothing.
  const RobotPath dup({{0, 0}, {0, 0}, {1, 0}, {1, 0}}, 1.0, 1.0);
  EXPECT_NEAR(dup.duration(), 1.0, 1e-12);
  EXPECT_THROW(RobotPath({{0, 0}, {1, 0}}, 0.0), std::invalid_argument);
  EXPECT_THROW(RobotPath({{0, 0}, {1, 0}}, 0.4, -1.0), std::invalid_argument);
}

TEST(RobotPathTest, MotionIsContinuousAndWithinSpeedLimits) {
  const RobotPath path = RobotPath::builtinFor("lab");
  const double dt = 0.05;
  Pose2D prev = path.poseAt(0.0);
  for (double t = dt; t <= path.duration() + dt; t += dt) {
    const Pose2D p = path.poseAt(t);
    ASSERT_LE(std::hypot(p.x - prev.x, p.y - prev.y), 0.4 * dt + 1e-9) << "t " << t;
    ASSERT_LE(std::abs(normalizeAngle(p.theta - prev.theta)), 0.8 * dt + 1e-9) << "t " << t;
    prev = p;
  }
}

TEST(RobotPathTest, BuiltinPathsHaveTheirShapes) {
  const RobotPath lab = RobotPath::builtinFor("lab");
  EXPECT_GT(lab.duration(), 5.0 * 60.0);
  EXPECT_LT(lab.duration(), 8.0 * 60.0);
  expectPose(lab.poseAt(0.0), 0, 0, 0);
  // It leaves the lab into the corridor, reaches both ends and comes back to the start.
  double min_x = 0, max_x = 0, max_y = 0;
  for (double t = 0; t <= lab.duration(); t += 0.5) {
    const Pose2D p = lab.poseAt(t);
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    max_y = std::max(max_y, p.y);
  }
  EXPECT_LT(min_x, -8.0);
  EXPECT_GT(max_x, 15.0);
  EXPECT_GT(max_y, 4.5);
  const Pose2D end = lab.poseAt(lab.duration());
  EXPECT_NEAR(std::hypot(end.x, end.y), 0.0, 1e-9);

  const RobotPath corridor = RobotPath::builtinFor("corridor");
  EXPECT_GT(corridor.duration(), 2.0 * 92.0 / 0.4);  // two laps of 92 m
  const RobotPath room = RobotPath::builtinFor("room");
  EXPECT_GT(room.duration(), 20.0 / 0.4);
  for (const char* name : {"wall", "no-such-world", "/maps/map.yaml"}) {
    const RobotPath p = RobotPath::builtinFor(name);
    EXPECT_EQ(p.duration(), 0.0) << name;
    expectPose(p.poseAt(10.0), 0, 0, 0);
  }
}

// Every pose along a built-in path keeps 0.4 m from walls, legs and furniture, checked with
// beams in 72 directions (so also between the table legs' 40 mm tubes a beam would miss: their
// spacing of 5 deg at 0.4 m is 35 mm, and the exact distances to circles are checked as well).
TEST(RobotPathTest, BuiltinPathsKeepClearOfObstacles) {
  constexpr double kClearance = 0.4;
  for (const std::string name : {"lab", "corridor", "room", "loop"}) {
    const World world = World::builtin(name);
    const RobotPath path = RobotPath::builtinFor(name);
    double closest = std::numeric_limits<double>::infinity();
    for (double t = 0.0; t <= path.duration(); t += 0.25) {
      const Pose2D p = path.poseAt(t);
      for (int k = 0; k < 72; ++k) {
        const double a = k * M_PI / 36.0;
        const double r = world.raycast(p.x, p.y, std::cos(a), std::sin(a), 20.0);
        ASSERT_GE(r, kClearance) << name << " t=" << t << " at (" << p.x << ", " << p.y << ")";
        closest = std::min(closest, r);
      }
      for (const Circle& c : world.circles()) {
        ASSERT_GE(std::hypot(p.x - c.cx, p.y - c.cy) - c.r, kClearance)
            << name << " t=" << t << " near circle (" << c.cx << ", " << c.cy << ")";
      }
      // And a beam along +x meets a wall (100 m: the loop's legs are 66 m): the path stays inside.
      ASSERT_TRUE(std::isfinite(world.raycast(p.x, p.y, 1.0, 0.0, 100.0))) << name << " t=" << t;
    }
    RecordProperty(name + "_closest_mm", static_cast<int>(closest * 1000.0));
  }
}

// The loop's tour: from 4 m short of the south-east corner one lap counter-clockwise to that
// corner, a half turn there and one lap clockwise back to the start, at 0.4 m/s, 8-15 minutes.
// The angle of the robot seen from the middle of the block (0, 8) goes up by a full turn and
// comes back down by one.
TEST(RobotPathTest, LoopTourDrivesALapEachWay) {
  const RobotPath loop = RobotPath::builtinFor("loop");
  EXPECT_GE(loop.duration(), 8.0 * 60.0);
  EXPECT_LE(loop.duration(), 15.0 * 60.0);
  RecordProperty("loop_tour_s", std::to_string(loop.duration()));
  expectPose(loop.startPose(), 28, 0, 0);
  const double start_angle = std::atan2(-8.0, 28.0);
  double angle = start_angle, previous = angle;  // unwrapped
  double highest = angle, highest_t = 0.0, lowest_after = angle;
  double length = 0.0;
  Pose2D last = loop.startPose();
  for (double t = 0.5; t <= loop.duration() + 0.5; t += 0.5) {
    const Pose2D p = loop.poseAt(t);
    length += std::hypot(p.x - last.x, p.y - last.y);
    last = p;
    angle += normalizeAngle(std::atan2(p.y - 8.0, p.x) - previous);
    previous = std::atan2(p.y - 8.0, p.x);
    if (angle > highest) {
      highest = angle;
      highest_t = t;
      lowest_after = angle;
    }
    lowest_after = std::min(lowest_after, angle);
  }
  EXPECT_NEAR(length, 328.0, 0.01);
  // Counter-clockwise: a full turn and the 4 m to the corner.
  const double corner_angle = std::atan2(-8.0, 32.0);
  EXPECT_NEAR(highest - start_angle, 2.0 * M_PI + corner_angle - start_angle, 1e-6);
  // Then clockwise: back down a full turn and a bit, ending where it started.
  EXPECT_NEAR(lowest_after, start_angle, 1e-6);
  EXPECT_NEAR(angle, start_angle, 1e-6);
  expectPose(loop.poseAt(loop.duration()), 28, 0, M_PI);
  // The half turn is at the corner, and the start is passed between the laps.
  expectPose(loop.poseAt(highest_t), 32, 0, 0, 0.25);
  int passes = 0;
  bool near = true;
  for (double t = 0.0; t <= loop.duration(); t += 0.05) {
    const Pose2D p = loop.poseAt(t);
    const bool now = std::hypot(p.x - 28.0, p.y) < 0.05;
    passes += now && !near ? 1 : 0;
    near = now;
  }
  EXPECT_EQ(passes, 3);  // near the end of the first lap, just after the half turn, the end
}

}  // namespace
}  // namespace lidarmap::sim
