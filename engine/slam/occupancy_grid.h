#pragma once

#include <cstdint>
#include <vector>

#include "geometry/pose2d.h"
#include "scan/laser_scan.h"

namespace lidarmap::slam {

// Update rule of the log-odds grid (names as hector_mapping's parameters).
struct GridUpdateOptions {
  double update_factor_free = 0.4;      // probability a free observation stands for
  double update_factor_occupied = 0.9;  // probability an endpoint observation stands for
  // No-return beams clear up to this distance (m) along the beam; 0 = they do not clear.
  double no_return_clear_distance = 0.0;
  double log_odds_limit = 15.0;  // |log-odds| is clamped so that a cell can still change its mind
  double max_cells = 64e6;       // the grid does not grow beyond this; cells outside are not updated
  // Neighbouring beams' endpoints closer than this (m) are joined by an occupied line: a wall seen
  // at a grazing angle is then a wall in the map, not a row of dots that the free rays between
  // them erode. 0 = endpoints only (hector_mapping).
  double endpoint_connect_distance = 0.3;
};

// A 2D occupancy grid in log-odds, in the map frame (metres). Cell (i, j) covers
// [origin_x + i*res, origin_x + (i+1)*res) x [origin_y + j*res, ...). The grid grows (by whole
// blocks, in any direction) when an update reaches near its edge, so no map size is ever guessed.
// Unknown cells hold log-odds 0 (p = 0.5).
class OccupancyGrid {
 public:
  // resolution in m/cell; the initial extent is a square of `initial_size` metres around (0, 0).
  explicit OccupancyGrid(double resolution = 0.05, double initial_size = 20.0, GridUpdateOptions options = {});

  double resolution() const { return resolution_; }
  int width() const { return width_; }
  int height() const { return height_; }
  double originX() const { return origin_x_; }  // world x of the lower-left corner of cell (0,0)
  double originY() const { return origin_y_; }
  std::size_t memoryBytes() const;
  const GridUpdateOptions& options() const { return options_; }

  // Map coordinates (continuous, in cells: cell (i, j)'s centre is at (i + 0.5, j + 0.5)).
  double toMapX(double wx) const { return (wx - origin_x_) / resolution_; }
  double toMapY(double wy) const { return (wy - origin_y_) / resolution_; }
  bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < width_ && j < height_; }

  float logOdds(int i, int j) const { return inside(i, j) ? cells_[index(i, j)] : 0.0f; }
  // Probability of occupancy, 0.5 for unknown or outside.
  double probability(int i, int j) const;
  bool known(int i, int j) const { return inside(i, j) && cells_[index(i, j)] != 0.0f; }
  // -1 unknown, 0..100 percent, as nav_msgs/OccupancyGrid (rows from the bottom).
  std::vector<int8_t> toPercent() const;

  // Integrates one scan taken from `pose` (the laser's pose in the map frame): free cells along
  // each beam, the endpoint cell occupied. A cell is updated at most once per scan (occupied wins).
  void update(const LaserScan& scan, const Pose2D& pose, double min_range, double max_range);

  // Bilinearly interpolated occupancy probability at a continuous map point (cells), with its
  // gradient (per cell). Hector's M(P) and dM/dP. Outside the grid: 0.5 ... treated as unknown.
  double interpolate(double mx, double my, double* dx = nullptr, double* dy = nullptr) const;

  // Grows the grid so that the world box [x0, x1] x [y0, y1] plus a margin is inside. Returns false
  // (and does not grow) when that would exceed max_cells.
  bool ensureContains(double x0, double y0, double x1, double y1);
  uint64_t refusedGrowths() const { return refused_growths_; }

  // Direct cell access (tests, copying between grids).
  void setLogOdds(int i, int j, float v);

 private:
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * width_ + i; }
  void markCell(int i, int j, float delta, bool occupied);
  // Marks the cells of the line from (i0, j0) to (i1, j1); the end cell too when `last`.
  void markLine(int i0, int j0, int i1, int j1, float delta, bool occupied, bool last);

  double resolution_;
  GridUpdateOptions options_;
  float free_delta_, occ_delta_;
  int width_ = 0, height_ = 0;
  double origin_x_ = 0, origin_y_ = 0;
  std::vector<float> cells_;
  std::vector<float> prob_;  // occupancy probability of each cell (kept with cells_, for matching)
  std::vector<uint32_t> stamp_;  // last update pass that touched the cell (once-per-scan rule)
  std::vector<uint8_t> marked_occupied_;  // the cell was marked occupied in the current pass
  uint32_t pass_ = 0;
  uint64_t refused_growths_ = 0;
};

}  // namespace lidarmap::slam
