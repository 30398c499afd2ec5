#pragma once

// Builders shared by the costmap tests.

#include <cmath>
#include <vector>

#include "costmap/costmap_2d.h"
#include "geometry/pose2d.h"
#include "scan/laser_scan.h"
#include "sim/world.h"

namespace lidarmap::costmap::testing {

// An LMS100-like scan (541 beams, 0.5 deg, -135..135 deg) cast from `sensor` into `world` plus
// `extra` circles, without noise; no hit within range_max is a no-return (0).
inline LaserScan castScan(const sim::World& world, const Pose2D& sensor,
                          const std::vector<sim::Circle>& extra = {}) {
  LaserScan scan;
  scan.angle_min = static_cast<float>(-3.0 * M_PI / 4.0);
  scan.angle_increment = static_cast<float>(M_PI / 360.0);
  scan.range_min = 0.05f;
  scan.range_max = 20.0f;
  scan.ranges.resize(541);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double a = sensor.theta + scan.angle(i);
    const double r =
        world.raycast(sensor.x, sensor.y, std::cos(a), std::sin(a), scan.range_max, extra);
    scan.ranges[i] = std::isfinite(r) ? static_cast<float>(r) : 0.0f;
  }
  return scan;
}

// A scan with `n` beams over [angle_min, angle_min + (n-1) * inc], all of range r.
inline LaserScan uniformScan(int n, float angle_min, float inc, float r) {
  LaserScan scan;
  scan.angle_min = angle_min;
  scan.angle_increment = inc;
  scan.range_min = 0.05f;
  scan.range_max = 20.0f;
  scan.ranges.assign(static_cast<std::size_t>(n), r);
  return scan;
}

inline int countCells(const Costmap2D& c, uint8_t value) {
  int n = 0;
  for (uint8_t v : c.cells()) n += v == value ? 1 : 0;
  return n;
}

// The distance (m) from the centre of cell (i, j) to the nearest of the circles' centres.
inline double nearestCentre(const Costmap2D& c, int i, int j, const std::vector<sim::Circle>& cs) {
  double wx = 0, wy = 0;
  c.mapToWorld(i, j, wx, wy);
  double best = 1e9;
  for (const sim::Circle& k : cs) best = std::min(best, std::hypot(wx - k.cx, wy - k.cy));
  return best;
}

}  // namespace lidarmap::costmap::testing
