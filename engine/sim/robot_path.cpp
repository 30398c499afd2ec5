#include "sim/robot_path.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lidarmap::sim {

RobotPath::RobotPath(std::vector<Waypoint> waypoints, double speed, double turn_rate, bool loop,
                     double initial_heading)
    : waypoints_(std::move(waypoints)) {
  if (!(speed > 0.0) || !std::isfinite(speed)) {
    throw std::invalid_argument("RobotPath: speed must be > 0 m/s");
  }
  if (!(turn_rate > 0.0) || !std::isfinite(turn_rate)) {
    throw std::invalid_argument("RobotPath: turn_rate must be > 0 rad/s");
  }
  if (waypoints_.empty()) return;
  stationary_ = {waypoints_.front().x, waypoints_.front().y, normalizeAngle(initial_heading)};

  std::vector<Waypoint> route = waypoints_;
  if (loop && route.size() > 1) route.push_back(route.front());

  Pose2D at = stationary_;
  double t = 0.0;
  for (std::size_t k = 1; k < route.size(); ++k) {
    const double dx = route[k].x - at.x, dy = route[k].y - at.y;
    const double dist = std::hypot(dx, dy);
    if (dist < 1e-9) continue;  // a repeated waypoint
    const double heading = std::atan2(dy, dx);
    const double turn = normalizeAngle(heading - at.theta);
    if (std::abs(turn) > 1e-12) {
      // Rotate the shorter way; `to.theta` is left unwrapped so interpolation is linear.
      Leg leg{t, t + std::abs(turn) / turn_rate, at, at, true};
      leg.to.theta = at.theta + turn;
      legs_.push_back(leg);
      t = leg.t1;
    }
    at.theta = heading;
    const Pose2D to{route[k].x, route[k].y, heading};
    legs_.push_back({t, t + dist / speed, at, to, false});
    t += dist / speed;
    at = to;
  }
  total_time_ = t;
}

Pose2D RobotPath::poseAt(double t) const {
  if (legs_.empty()) return stationary_;
  if (!(t > 0.0)) t = 0.0;  // also NaN
  t = std::min(t, total_time_);
  // The first leg that ends at or after t.
  const auto it = std::lower_bound(legs_.begin(), legs_.end(), t,
                                   [](const Leg& leg, double v) { return leg.t1 < v; });
  const Leg& leg = it == legs_.end() ? legs_.back() : *it;
  const double span = leg.t1 - leg.t0;
  const double f = span > 0.0 ? std::clamp((t - leg.t0) / span, 0.0, 1.0) : 1.0;
  if (leg.turn) {
    return {leg.from.x, leg.from.y,
            normalizeAngle(leg.from.theta + f * (leg.to.theta - leg.from.theta))};
  }
  return {leg.from.x + f * (leg.to.x - leg.from.x), leg.from.y + f * (leg.to.y - leg.from.y),
          leg.to.theta};
}

RobotPath RobotPath::stationary(const Pose2D& p) {
  RobotPath path;
  path.waypoints_ = {{p.x, p.y}};
  path.stationary_ = {p.x, p.y, normalizeAngle(p.theta)};
  return path;
}

namespace {

// The lab tour (see makeLab in world_builtins.cpp for the layout). Lanes: south y = -1.9, north
// y = 2.3, west x = -0.9, east x = 6.0, between the tables x = 3.2; the doorway is crossed at
// x = 5.45 and the corridor driven on its centre line y = 4.7. The robot drives a figure of
// eight around the tables, goes out to both corridor ends, comes back and drives the lab lanes
// the other way round, ending where it started: 108.6 m and 21 turns, about 5.3 min.
RobotPath labTour() {
  return RobotPath({{0.0, 0.0},   {0.0, -1.9}, {6.0, -1.9}, {6.0, 2.3},  {3.2, 2.3},  {3.2, -1.9},
                    {-0.9, -1.9}, {-0.9, 2.3}, {5.45, 2.3}, {5.45, 4.7},  // through the doorway
                    {-8.3, 4.7},                // west end of the corridor
                    {15.3, 4.7},                // east end
                    {5.45, 4.7},  {5.45, 2.3},  // back in the lab
                    {6.0, 2.3},   {6.0, -1.9}, {3.2, -1.9}, {3.2, 2.3},  {-0.9, 2.3}, {-0.9, -1.9},
                    {0.0, -1.9},  {0.0, 0.0}},
                   0.4, 0.8, false, 0.0);
}

// Two laps of the ring corridor on its centre line, counter-clockwise, back to the origin.
RobotPath corridorLaps() {
  std::vector<RobotPath::Waypoint> wp{{0.0, 0.0}};
  for (int lap = 0; lap < 2; ++lap) {
    wp.insert(wp.end(), {{16.0, 0.0}, {16.0, 14.0}, {-16.0, 14.0}, {-16.0, 0.0}});
  }
  return RobotPath(std::move(wp), 0.4, 0.8, true, 0.0);
}

// A loop 1 m inside the walls of the 8 m x 6 m room.
RobotPath roomLoop() {
  return RobotPath(
      {{0.0, 0.0}, {3.0, 0.0}, {3.0, 2.0}, {-3.0, 2.0}, {-3.0, -2.0}, {3.0, -2.0}, {3.0, 0.0}}, 0.4,
      0.8, true, 0.0);
}

// The ring corridor of "loop" on its centre line (a 64 m x 16 m rectangle), starting 4 m short
// of the south-east corner, facing it: one lap counter-clockwise to that corner, a half turn on
// the spot there, one lap clockwise and back to the start. 328 m and 9 turns, 839.6 s (14.0 min).
// The start and the half turn are where the scans see the corner's walls: from the middle of a
// long leg nothing in range tells how fast the robot moves, so a mapper without odometry that
// started there (or turned there) could not know it was moving at all.
RobotPath loopLaps() {
  return RobotPath({{28.0, 0.0},
                    {32.0, 0.0},
                    {32.0, 16.0},
                    {-32.0, 16.0},
                    {-32.0, 0.0},
                    {32.0, 0.0},  // the half turn
                    {-32.0, 0.0},
                    {-32.0, 16.0},
                    {32.0, 16.0},
                    {32.0, 0.0},
                    {28.0, 0.0}},
                   0.4, 0.8, false, 0.0);
}

}  // namespace

RobotPath RobotPath::builtinFor(const std::string& world_name) {
  if (world_name == "lab") return labTour();
  if (world_name == "corridor") return corridorLaps();
  if (world_name == "room") return roomLoop();
  if (world_name == "loop") return loopLaps();
  return stationary({0.0, 0.0, 0.0});
}

}  // namespace lidarmap::sim
