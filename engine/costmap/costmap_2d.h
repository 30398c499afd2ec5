#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "costmap/cost_values.h"
#include "costmap/point2d.h"

namespace lidarmap::costmap {

// A grid of uint8 costs (cost_values.h) in a world frame (metres). Cell (i, j) covers
// [origin_x + i*res, origin_x + (i+1)*res) x [origin_y + j*res, ...); cells are stored row-major
// from the bottom row (index j * size_x + i), as nav_msgs/OccupancyGrid. Cell windows are given
// as [x0, xn) x [y0, yn), upper bounds excluded. Not thread-safe: one owner updates it.
class Costmap2D {
 public:
  Costmap2D() = default;
  // size in cells, resolution in m/cell, origin in metres (the outer corner of cell (0, 0)); all
  // cells hold default_value.
  Costmap2D(int size_x, int size_y, double resolution, double origin_x, double origin_y,
            uint8_t default_value = kFreeSpace);

  int sizeX() const { return size_x_; }
  int sizeY() const { return size_y_; }
  double resolution() const { return resolution_; }
  double originX() const { return origin_x_; }
  double originY() const { return origin_y_; }
  double sizeInMetersX() const { return size_x_ * resolution_; }
  double sizeInMetersY() const { return size_y_ * resolution_; }
  // Same size, resolution and origin (origin compared to a thousandth of a cell).
  bool sameGeometry(const Costmap2D& other) const;

  bool contains(int mx, int my) const { return mx >= 0 && my >= 0 && mx < size_x_ && my < size_y_; }
  std::size_t index(int mx, int my) const {
    return static_cast<std::size_t>(my) * static_cast<std::size_t>(size_x_) +
           static_cast<std::size_t>(mx);
  }
  void indexToCells(std::size_t index, int& mx, int& my) const {
    my = static_cast<int>(index / static_cast<std::size_t>(size_x_));
    mx = static_cast<int>(index - static_cast<std::size_t>(my) * static_cast<std::size_t>(size_x_));
  }
  uint8_t getCost(int mx, int my) const { return cells_[index(mx, my)]; }
  void setCost(int mx, int my, uint8_t cost) { cells_[index(mx, my)] = cost; }
  uint8_t* data() { return cells_.data(); }
  const uint8_t* data() const { return cells_.data(); }
  const std::vector<uint8_t>& cells() const { return cells_; }

  // The centre of cell (mx, my), metres.
  void mapToWorld(int mx, int my, double& wx, double& wy) const;
  // The cell holding (wx, wy); false (and mx, my unchanged) outside the map.
  bool worldToMap(double wx, double wy, int& mx, int& my) const;
  // The cell holding (wx, wy), possibly outside the map.
  void worldToMapNoBounds(double wx, double wy, int& mx, int& my) const;
  // The cell holding (wx, wy), clamped into the map.
  void worldToMapEnforceBounds(double wx, double wy, int& mx, int& my) const;
  // A distance in metres as a whole number of cells, rounded up (costmap_2d's cellDistance).
  int cellDistance(double world_distance) const;

  uint8_t defaultValue() const { return default_value_; }
  // The value resetMap and new cells take; existing cells are unchanged.
  void setDefaultValue(uint8_t value) { default_value_ = value; }
  // Sets the cells of [x0, xn) x [y0, yn) (clipped to the map) to the default value.
  void resetMap(int x0, int y0, int xn, int yn);
  void resetMap() { resetMap(0, 0, size_x_, size_y_); }
  // New geometry; every cell holds the default value.
  void resizeMap(int size_x, int size_y, double resolution, double origin_x, double origin_y);
  // Moves the map to a new origin, snapped to this map's cell grid (floor): cells that stay
  // inside keep their cost at the same world place, the cells that come in take the default.
  void updateOrigin(double new_origin_x, double new_origin_y);

  // A copy of the cells [x0, xn) x [y0, yn) (clipped), with the origin of its first cell.
  Costmap2D window(int x0, int y0, int xn, int yn) const;
  // Makes this map a copy of the part of `map` that starts at the world point (win_origin_x,
  // win_origin_y) and is win_size_x x win_size_y metres (costmap_2d's copyCostmapWindow). False
  // when the window does not lie inside `map`.
  bool copyCostmapWindow(const Costmap2D& map, double win_origin_x, double win_origin_y,
                         double win_size_x, double win_size_y);

  // The cells covered by a polygon given in world metres: its outline (digital lines between the
  // vertices' cells) and everything between, column by column, which is exact for a convex
  // polygon. Cells outside the map are left out.
  void convexFillCells(const std::vector<Point2D>& polygon, std::vector<std::size_t>& cells) const;
  // Sets the cells of convexFillCells(polygon) to `cost`; false for fewer than 3 vertices.
  bool setConvexPolygonCost(const std::vector<Point2D>& polygon, uint8_t cost);

 private:
  int size_x_ = 0;
  int size_y_ = 0;
  double resolution_ = 0.05;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  uint8_t default_value_ = kFreeSpace;
  std::vector<uint8_t> cells_;
};

}  // namespace lidarmap::costmap
