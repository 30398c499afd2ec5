#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/map_file.h"
#include "slam/occupancy_grid.h"

namespace lidarmap::session {

// The cells of a rectangle of a grid, inclusive; empty when max < min.
struct CellBox {
  int min_x = 0, min_y = 0;
  int max_x = -1, max_y = -1;
  bool empty() const { return max_x < min_x || max_y < min_y; }
  int width() const { return empty() ? 0 : max_x - min_x + 1; }
  int height() const { return empty() ? 0 : max_y - min_y + 1; }
};

// An immutable picture of the mapper's finest grid for viewers, in the nav_msgs/OccupancyGrid
// convention: row-major from the bottom row (cells[0] is the cell at the origin), -1 unknown,
// 0..100 occupancy in percent. Built on the mapping thread, shared by every snapshot until the
// map changes; `revision` grows by one with each new image of a session.
struct MapImage {
  int width = 0;             // cells
  int height = 0;            // cells
  double resolution = 0.05;  // m per cell
  double origin_x = 0.0;     // m, map frame: the outer corner of cell (0, 0)
  double origin_y = 0.0;
  std::vector<int8_t> cells;  // width * height
  uint64_t revision = 0;

  std::size_t known_cells = 0;     // cells that are not -1
  std::size_t occupied_cells = 0;  // cells >= kOccupiedPercent
  CellBox known;                   // the bounding box of the known cells

  static constexpr int8_t kOccupiedPercent = 65;  // map_server's default occupied_thresh

  int8_t at(int x, int y) const {
    return cells[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                 static_cast<std::size_t>(x)];
  }
  double widthMetres() const { return width * resolution; }
  double heightMetres() const { return height * resolution; }

  // Copies the grid's occupancy (one pass over it; the grid is not kept).
  static MapImage fromGrid(const slam::OccupancyGrid& grid, uint64_t revision);
  // The cells of a map file's grid (yaw ignored).
  static MapImage fromOccupancyMap(const io::OccupancyMap& map, uint64_t revision);

 private:
  void summarize();  // known_cells, occupied_cells and known from the cells
};

// The whole of `image` as a map file's grid (the same cells, -1 unknown, 0..100).
io::OccupancyMap toOccupancyMap(const MapImage& image);

// The known part of `image` with `margin` cells of unknown around it (clipped to the image), as
// a map file's grid; a single unknown cell at the origin when nothing is known.
io::OccupancyMap cropToKnown(const MapImage& image, int margin = 5);

}  // namespace lidarmap::session
