#pragma once

#include <cstdlib>

namespace lidarmap::costmap {

// Visits the cells of the digital straight line from (x0, y0) to (x1, y1), both ends included, in
// order from the first (Bresenham, "Algorithm for computer control of a digital plotter", IBM
// Systems Journal 1965; the all-octant integer form). Neighbouring cells may touch diagonally.
// visit(x, y) returns false to stop the walk.
template <typename Visit>
void bresenhamLine(int x0, int y0, int x1, int y1, Visit&& visit) {
  const int dx = std::abs(x1 - x0), dy = std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx - dy;
  int x = x0, y = y0;
  for (;;) {
    if (!visit(x, y)) return;
    if (x == x1 && y == y1) return;
    const int e2 = 2 * err;
    if (e2 > -dy) {
      err -= dy;
      x += sx;
    }
    if (e2 < dx) {
      err += dx;
      y += sy;
    }
  }
}

}  // namespace lidarmap::costmap
