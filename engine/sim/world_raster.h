#pragma once

// Private to engine/sim: the occupancy raster behind World::fromMapFile.

#include <cstdint>
#include <vector>

#include "sim/grid_traversal.h"
#include "sim/world.h"

namespace lidarmap::sim {

// Occupied cells of a map_server map as solid squares. The raster frame has its origin at the
// lower-left corner of the lower-left pixel (the map's `origin` pose) with x along the image
// columns and y up the image (image row 0 is the top, so it is raster row height-1).
struct World::Raster {
  GridFrame grid;  // in the raster frame: x0 = y0 = 0, cell = resolution
  double origin_x = 0.0, origin_y = 0.0, origin_yaw = 0.0;  // raster frame in the world, m/rad
  std::vector<uint8_t> occupied;  // grid.nx * grid.ny, row j = raster row (bottom first)
  // Same layout: 1 where map_server would call the pixel neither free nor occupied (unknown, or
  // a scaled occupancy between the thresholds). The simulator's beams pass through such pixels;
  // the planner (ClearanceGrid) treats them as blocked.
  std::vector<uint8_t> unknown;

  bool isOccupied(int i, int j) const {
    return occupied[static_cast<std::size_t>(j) * static_cast<std::size_t>(grid.nx) +
                    static_cast<std::size_t>(i)] != 0;
  }
  // Distance along the unit direction (dx, dy) from (ox, oy), both in the world frame, to the
  // boundary of the first occupied cell (0 when starting inside one), or +inf within max_range.
  double raycast(double ox, double oy, double dx, double dy, double max_range) const;
  Bounds bounds() const;
};

}  // namespace lidarmap::sim
