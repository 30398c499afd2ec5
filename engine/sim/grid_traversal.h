#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace lidarmap::sim {

// An axis-aligned uniform grid: cell (i, j) covers [x0 + i*cell, x0 + (i+1)*cell) x
// [y0 + j*cell, y0 + (j+1)*cell), for 0 <= i < nx, 0 <= j < ny. Metres.
struct GridFrame {
  double x0 = 0.0, y0 = 0.0;
  double cell = 1.0;
  int nx = 0, ny = 0;
};

// Clips the ray o + t*d, t in [t_min, t_max], to the grid's box (slab method). Returns false when
// the clipped interval is empty.
inline bool clipRayToGrid(const GridFrame& g, double ox, double oy, double dx, double dy,
                          double& t_min, double& t_max) {
  const double lo[2] = {g.x0, g.y0};
  const double hi[2] = {g.x0 + g.nx * g.cell, g.y0 + g.ny * g.cell};
  const double o[2] = {ox, oy};
  const double d[2] = {dx, dy};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (o[k] < lo[k] || o[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - o[k]) / d[k];
    double tb = (hi[k] - o[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t_min = std::max(t_min, ta);
    t_max = std::min(t_max, tb);
  }
  return t_min <= t_max;
}

// Visits, in order along the ray, the cells pierced by o + t*d for t in [0, t_max] (d need not be
// unit; t is in units of |d|). visit(i, j, t_enter, t_exit) returns true to stop the walk.
//
// Amanatides & Woo, "A Fast Voxel Traversal Algorithm for Ray Tracing", Eurographics 1987:
// after finding the first cell, step to the neighbour whose boundary the ray crosses first. The
// crossing times are recomputed from the boundary coordinates at each step (not accumulated), so
// t_enter of a cell is the exact distance to its boundary up to one rounding.
template <typename Visit>
void traverseGrid(const GridFrame& g, double ox, double oy, double dx, double dy, double t_max,
                  Visit&& visit) {
  if (g.nx <= 0 || g.ny <= 0 || !(g.cell > 0.0)) return;
  double t_in = 0.0, t_out = t_max;
  if (!clipRayToGrid(g, ox, oy, dx, dy, t_in, t_out)) return;

  const double px = ox + t_in * dx, py = oy + t_in * dy;
  int i = static_cast<int>(std::floor((px - g.x0) / g.cell));
  int j = static_cast<int>(std::floor((py - g.y0) / g.cell));
  i = std::clamp(i, 0, g.nx - 1);
  j = std::clamp(j, 0, g.ny - 1);
  const int step_x = dx > 0.0 ? 1 : (dx < 0.0 ? -1 : 0);
  const int step_y = dy > 0.0 ? 1 : (dy < 0.0 ? -1 : 0);
  constexpr double kInf = std::numeric_limits<double>::infinity();

  // Time at which the ray leaves the current cell through its x (resp. y) boundary.
  auto next_x = [&](int ci) {
    if (step_x == 0) return kInf;
    const double bx = g.x0 + (ci + (step_x > 0 ? 1 : 0)) * g.cell;
    return (bx - ox) / dx;
  };
  auto next_y = [&](int cj) {
    if (step_y == 0) return kInf;
    const double by = g.y0 + (cj + (step_y > 0 ? 1 : 0)) * g.cell;
    return (by - oy) / dy;
  };

  double t_enter = t_in;
  double tx = next_x(i), ty = next_y(j);
  for (;;) {
    const double t_exit = std::min({tx, ty, t_out});
    if (visit(i, j, t_enter, std::max(t_exit, t_enter))) return;
    if (t_exit >= t_out) return;
    if (tx <= ty) {
      i += step_x;
      t_enter = std::max(t_enter, tx);
      if (i < 0 || i >= g.nx) return;
      tx = next_x(i);
    } else {
      j += step_y;
      t_enter = std::max(t_enter, ty);
      if (j < 0 || j >= g.ny) return;
      ty = next_y(j);
    }
  }
}

}  // namespace lidarmap::sim
