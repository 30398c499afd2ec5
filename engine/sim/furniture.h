#pragma once

// Private to engine/sim: furniture drawn into a World, shared by the built-in worlds.

#include <cmath>
#include <vector>

#include "sim/world.h"

namespace lidarmap::sim {

// Table legs are 40 mm tubes; the table top is above the scan plane, so only legs are seen.
constexpr double kLegRadius = 0.020;
constexpr double kLegInset = 0.05;  // leg centre from the table-top corner

// A table with its top's corner at (x, y) and the given size: four legs.
inline void addTable(World& w, double x, double y, double width, double depth) {
  const double x0 = x + kLegInset, x1 = x + width - kLegInset;
  const double y0 = y + kLegInset, y1 = y + depth - kLegInset;
  w.addCircle({x0, y0, kLegRadius});
  w.addCircle({x1, y0, kLegRadius});
  w.addCircle({x1, y1, kLegRadius});
  w.addCircle({x0, y1, kLegRadius});
}

// A box of the given size centred at (cx, cy), rotated by yaw (rad).
inline void addRotatedBox(World& w, double cx, double cy, double length, double width, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double hx = length / 2, hy = width / 2;
  const double corners[4][2] = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
  std::vector<double> xy;
  for (const auto& p : corners) {
    xy.push_back(cx + c * p[0] - s * p[1]);
    xy.push_back(cy + s * p[0] + c * p[1]);
  }
  w.addPolyline(xy, true);
}

}  // namespace lidarmap::sim
