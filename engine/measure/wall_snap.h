#pragma once

// Snapping a point to a wall: the centre of the nearest occupied cell of an occupancy grid
// within a radius.

#include <cstdint>
#include <optional>

#include "measure/measurement.h"

namespace lidarmap::measure {

// A read-only view of an occupancy grid in the nav_msgs/OccupancyGrid convention (row-major
// from the bottom row, -1 unknown, 0..100 percent), as io::OccupancyMap and session::MapImage
// hold one. The cells are not owned and must outlive the view.
struct GridView {
  int width = 0;
  int height = 0;
  double resolution = 0.05;  // m per cell
  double origin_x = 0.0;     // m: the outer corner of cell (0, 0)
  double origin_y = 0.0;
  const int8_t* cells = nullptr;  // width * height
};

struct SnapOptions {
  double radius = 0.25;         // m: cells farther than this (centre to point) are not taken
  int occupied_threshold = 65;  // cells with a value >= this are walls (map_server's 0.65)
};

// The centre of the occupied cell nearest to `p` (Euclidean, centre to point) whose centre lies
// within options.radius; nullopt when there is none (or the grid is empty). Ties go to the
// cell with the lower row, then the lower column, so the answer is deterministic.
std::optional<MapPoint> snapToWall(const GridView& grid, const MapPoint& p,
                                   const SnapOptions& options = {});

}  // namespace lidarmap::measure
