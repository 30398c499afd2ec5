#pragma once

#include <cmath>
#include <cstdlib>
#include <limits>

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

// Visits every cell the segment from (x0, y0) to (x1, y1) passes through, in order from the
// first, ending with the cell that holds (x1, y1). Coordinates are in cells (cell (i, j) covers
// [i, i + 1) x [j, j + 1)). Amanatides & Woo, "A Fast Voxel Traversal Algorithm for Ray
// Tracing", Eurographics 1987: step into the neighbour whose boundary the segment crosses
// first. Unlike a Bresenham line between cell centres, no cell the real segment crosses is
// missed. visit(i, j) returns false to stop the walk.
template <typename Visit>
void traverseSegment(double x0, double y0, double x1, double y1, Visit&& visit) {
  int i = static_cast<int>(std::floor(x0)), j = static_cast<int>(std::floor(y0));
  const int i_end = static_cast<int>(std::floor(x1)), j_end = static_cast<int>(std::floor(y1));
  const double dx = x1 - x0, dy = y1 - y0;
  const int si = i_end > i ? 1 : (i_end < i ? -1 : 0);
  const int sj = j_end > j ? 1 : (j_end < j ? -1 : 0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Parameter t in [0, 1] along the segment at which the next x (y) boundary is crossed.
  double t_x = si == 0 ? kInf : (si > 0 ? (i + 1 - x0) : (x0 - i)) / std::abs(dx);
  double t_y = sj == 0 ? kInf : (sj > 0 ? (j + 1 - y0) : (y0 - j)) / std::abs(dy);
  const double step_x = si == 0 ? kInf : 1.0 / std::abs(dx);
  const double step_y = sj == 0 ? kInf : 1.0 / std::abs(dy);
  for (;;) {
    if (!visit(i, j)) return;
    const bool x_done = i == i_end, y_done = j == j_end;
    if (x_done && y_done) return;
    // Rounding can only move a tie; it never takes the walk past the end cell.
    if (y_done || (!x_done && t_x < t_y)) {
      i += si;
      t_x += step_x;
    } else {
      j += sj;
      t_y += step_y;
    }
  }
}

}  // namespace lidarmap::costmap
