#pragma once

#include <vector>

#include "sim/grid_traversal.h"
#include "sim/world.h"

namespace lidarmap::sim {

// A coarse planning grid over a World that holds, for every cell, a lower bound of the distance
// from any point of the cell to the nearest obstacle, m. Obstacles are the world's segments and
// circles and, for a map world, its occupied and unknown pixels and everything outside the map;
// a world without a raster is fenced by its bounding box (grown by one cell).
//
// The bound comes from an exact Euclidean distance transform of a fine image of blocked pixels
// (the map's own pixels, or cell/2 for a world without a raster, into which segments and circles
// are rasterised conservatively): Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled
// Functions", Theory of Computing 8 (2012), one lower-envelope-of-parabolas pass down the
// columns, then one along the rows. If a pixel's centre is d from the nearest blocked pixel's
// centre, every point of the pixel (within h/sqrt(2) of its centre) is at least d - h*sqrt(2)
// from that pixel's square (h the pixel size); a cell takes the smallest bound of its pixels.
class ClearanceGrid {
 public:
  // cell: the planning cell size, m; for a map world it is rounded to a whole number of pixels.
  // Throws std::invalid_argument when cell is not > 0.
  explicit ClearanceGrid(const World& world, double cell = 0.1);

  // The grid in its own frame: the map raster's frame (see world_raster.h) for a map world,
  // else the world frame. cellOf and cellCentre convert from and to world coordinates.
  const GridFrame& frame() const { return grid_; }
  int nx() const { return grid_.nx; }
  int ny() const { return grid_.ny; }
  double cellSize() const { return grid_.cell; }

  // The clearance bound of cell (i, j), m: 0 for blocked cells and outside the grid.
  double clearance(int i, int j) const {
    if (i < 0 || j < 0 || i >= grid_.nx || j >= grid_.ny) return 0.0;
    return clear_[index(i, j)];
  }
  // The clearance bound at a world point: that of the cell containing it.
  double clearanceAt(double x, double y) const;
  // The cell containing world point (x, y); false when it lies outside the grid.
  bool cellOf(double x, double y, int& i, int& j) const;
  // The world coordinates of cell (i, j)'s centre.
  void cellCentre(int i, int j, double& x, double& y) const;
  // Whether every point of the straight segment between two world points keeps at least
  // `clearance` (m) from obstacles, judged by the bounds of the cells the segment crosses.
  bool segmentClear(double x0, double y0, double x1, double y1, double clearance) const;

  std::size_t index(int i, int j) const {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(grid_.nx) +
           static_cast<std::size_t>(i);
  }

 private:
  void toGrid(double x, double y, double& gx, double& gy) const;

  GridFrame grid_;
  double origin_x_ = 0.0, origin_y_ = 0.0, origin_yaw_ = 0.0;  // grid frame in the world, m/rad
  std::vector<double> clear_;                                  // nx * ny, row j from the bottom
};

}  // namespace lidarmap::sim
