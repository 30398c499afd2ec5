#pragma once

#include <string>
#include <vector>

#include "geometry/pose2d.h"

namespace lidarmap::sim {

// A robot path through waypoints driven at a constant linear speed, turning on the spot at each
// waypoint at a constant angular speed (as a differential-drive robot would). A path with one
// waypoint is a standing robot.
class RobotPath {
 public:
  struct Waypoint {
    double x, y;
  };
  RobotPath() = default;
  // speed in m/s, turn_rate in rad/s; `loop` drives back to the first waypoint at the end.
  RobotPath(std::vector<Waypoint> waypoints, double speed = 0.4, double turn_rate = 0.8,
            bool loop = false, double initial_heading = 0.0);

  // Ground-truth pose at time t (s); clamped to the end of the path.
  Pose2D poseAt(double t) const;
  // Total time to drive the path, s.
  double duration() const { return total_time_; }
  bool empty() const { return waypoints_.empty(); }

  // A standing robot at the given pose.
  static RobotPath stationary(const Pose2D& p);
  // The default path of a built-in world (a tour with revisits), or a stationary robot at the
  // origin for worlds without one.
  static RobotPath builtinFor(const std::string& world_name);

 private:
  struct Leg {
    double t0, t1;  // time span
    Pose2D from, to;
    bool turn;  // true: rotate in place from.theta → to.theta; false: drive straight
  };
  std::vector<Waypoint> waypoints_;
  std::vector<Leg> legs_;
  double total_time_ = 0.0;
  Pose2D stationary_;
};

}  // namespace lidarmap::sim
