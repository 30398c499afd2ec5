#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "geometry/pose2d.h"

namespace lidarmap::sim {

class World;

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
  // The waypoints as given (without the closing one of a loop), world metres.
  const std::vector<Waypoint>& waypoints() const { return waypoints_; }
  // The pose at t = 0: the first waypoint with the initial heading.
  Pose2D startPose() const { return poseAt(0.0); }

  // A standing robot at the given pose.
  static RobotPath stationary(const Pose2D& p);
  // The default path of a built-in world (a tour with revisits), or a stationary robot at the
  // origin for worlds without one ("office" has none: it is explored, see forWorld).
  static RobotPath builtinFor(const std::string& world_name);
  // The path to simulate in `world`: builtinFor(name) for the built-in worlds with a tour (the
  // tours of "lab", "corridor", "room" and "loop"; "wall" stands at the origin), else a
  // six-minute explore(world, 360 s, seed) with clearance 0.5 m, or the widest of 0.4, 0.3,
  // 0.25 and 0.2 m that leaves half the area 0.2 m does (small arenas such as the TurtleBot3
  // world; the office, whose 0.9-1.0 m doors take 0.3 m).
  static RobotPath forWorld(const World& world, uint64_t seed = 1);
  // The same with an exploration of `duration_s` (s) that comes back to the start `returns`
  // times (see explore); the tours of the built-in worlds ignore both.
  static RobotPath forWorld(const World& world, uint64_t seed, double duration_s, int returns);
  // A mapping run through any world: from a start in free space (the origin when it has the
  // clearance, else the free cell nearest the middle of the largest free area) to goals drawn
  // from `seed` that favour ground not yet driven over, each reached by the cheapest grid path
  // (which keeps clear of obstacles and prefers new ground) straightened where the clearance
  // allows, for as long as the way home still fits in the time; then back to the start. With
  // `returns` > 1 the run is that many excursions, excursion k ending at the start once the
  // way home fills the time up to k * duration_s / returns (an overshoot shortens the next
  // one); later excursions still favour ground not driven over by the earlier ones. The path
  // lasts at least duration_s, and a few per cent more (up to 7% on the Nav2 maps); with
  // duration_s <= 0 the robot stands at the start. Every point of the path keeps `clearance`
  // (m) from obstacles, unknown map space and the map's edge; the robot drives at `speed`
  // (m/s) and turns in place at `turn_rate` (rad/s), facing its first leg at t = 0.
  // Deterministic for a given seed. Throws std::invalid_argument on a bad argument and
  // std::runtime_error when the world has no free space with that clearance.
  static RobotPath explore(const World& world, double duration_s, uint64_t seed,
                           double clearance = 0.5, double speed = 0.4, double turn_rate = 0.8,
                           int returns = 1);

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
