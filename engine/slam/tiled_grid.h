#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "geometry/pose2d.h"
#include "scan/laser_scan.h"
#include "slam/occupancy_grid.h"

namespace lidarmap::slam {

// A log-odds occupancy grid made of fixed-size tiles held by shared_ptr<const Tile>, for the
// particle filter: copying a TiledGrid copies only its table of tile pointers, and writing a cell
// clones the cell's tile first when another grid still holds it (copy-on-write), so particles that
// descend from one ancestor share every tile neither has written since.
// Cell (i, j) covers the world square [i*res, (i+1)*res) x [j*res, (j+1)*res) (map frame, m);
// i and j may be negative: the table grows in any direction. Cells of tiles never written are
// unknown (log-odds 0). The update rule is OccupancyGrid's (hector_mapping's): free cells along
// each beam (Bresenham), the endpoint occupied, each cell at most once per scan (occupied wins).
// A grid is not thread-safe, but distinct grids sharing tiles may be used from distinct threads.
class TiledGrid {
 public:
  static constexpr int kTileBits = 6;
  static constexpr int kTileSize = 1 << kTileBits;  // cells per tile side (64: 3.2 m at 0.05 m)
  static constexpr int kTileCells = kTileSize * kTileSize;
  struct Tile {
    std::array<float, kTileCells> log_odds{};  // row-major, (i, j) at j * kTileSize + i
    // What the matching query reads, packed in 16 bits per cell (half the bytes of the
    // log-odds): the sign of the log-odds in bits 14-15 (kFree, kOccupied, 0 unknown) and the mean
    // of the beam endpoints that hit the cell (gmapping's accumulated hit point) as an offset
    // from the cell's centre, x in bits 7-13 and y in bits 0-6, each a 7-bit two's complement
    // count of 1/kOffsetScale cells. No hits: the centre.
    std::array<uint16_t, kTileCells> cell{};
    // How many hits the mean averages (capped, so that it keeps following a moved wall).
    std::array<uint8_t, kTileCells> hits{};
  };
  static constexpr uint16_t kFree = 1, kOccupied = 2;
  static constexpr double kOffsetScale = 126.0;  // offsets -63..63: +-0.5 cell
  static int cellState(uint16_t c) { return c >> 14; }
  static int offsetX(uint16_t c) { return (((c >> 7) & 127) ^ 64) - 64; }
  static int offsetY(uint16_t c) { return ((c & 127) ^ 64) - 64; }

  // resolution in m/cell. Only the update factors and log_odds_limit of `options` are used.
  explicit TiledGrid(double resolution = 0.05, GridUpdateOptions options = {});

  double resolution() const { return resolution_; }
  // The cell containing a world point.
  int cellX(double wx) const { return floorInt(wx * inv_resolution_); }
  int cellY(double wy) const { return floorInt(wy * inv_resolution_); }

  float logOdds(int i, int j) const {
    const Tile* t = tile(i >> kTileBits, j >> kTileBits);
    return t ? t->log_odds[(j & (kTileSize - 1)) * kTileSize + (i & (kTileSize - 1))] : 0.0f;
  }
  bool occupied(int i, int j) const { return logOdds(i, j) > 0.0f; }
  bool known(int i, int j) const { return logOdds(i, j) != 0.0f; }
  // The mean hit point of a cell (world, m): its centre when no beam ended there.
  void hitPoint(int i, int j, double& wx, double& wy) const;
  // Probability of occupancy, 0.5 for unknown.
  double probability(int i, int j) const;
  void setLogOdds(int i, int j, float v);

  // Integrates one scan taken from `pose` (laser pose, map frame): beams with a range in
  // [min_range, max_range] (and valid for the scan) mark free cells up to their endpoint and the
  // endpoint cell occupied.
  void update(const LaserScan& scan, const Pose2D& pose, double min_range, double max_range);

  // The matching query (gmapping's): among the cells within `kernel` cells of the cell of the
  // endpoint (ex, ey), those occupied whose counterpart at the same offset from the cell of the
  // free point (fx, fy) (the endpoint moved back along the beam by about a cell) is free; returns
  // the squared distance (m^2) from the endpoint to the nearest such cell's mean hit point (its
  // centre if it has none), or -1 if none. The mean hit points make the match sub-cell.
  double nearestOccupiedDistanceSq(double ex, double ey, double fx, double fy, int kernel) const;

  // Hector's smooth map query: the occupancy probability (unknown 0.5) bilinearly interpolated
  // between cell centres at the world point (wx, wy); dx and dy (either may be null) receive its
  // gradient, per metre. At `level` L > 0 the grid is seen coarsened 2^L times (0 <= L <= 4),
  // each coarse cell the most occupied of its fine cells (max-pooled), which widens the basin a
  // Gauss-Newton match converges from. One tile lookup per (coarse) cell, one for all four at
  // level 0 when the 2x2 neighbourhood lies in one tile.
  double interpolate(double wx, double wy, double* dx, double* dy, int level = 0) const;

  // Tiles allocated in this grid (shared or not), and their bytes plus the pointer table's.
  std::size_t tileCount() const;
  std::size_t memoryBytes() const;
  // Distinct tiles over a set of grids and their bytes (plus every grid's table): the memory the
  // set really holds.
  static std::size_t uniqueTileCount(const std::vector<const TiledGrid*>& grids);
  static std::size_t uniqueMemoryBytes(const std::vector<const TiledGrid*>& grids);

  // The cell box covered by the tile table (empty when nothing was written): [i0, i1) x [j0, j1).
  void cellBounds(int& i0, int& j0, int& i1, int& j1) const;
  // The known cells as an OccupancyGrid of the same resolution (for export and display).
  OccupancyGrid toOccupancyGrid() const;

 private:
  static int floorInt(double v) {
    const int k = static_cast<int>(v);
    return k - (v < k ? 1 : 0);
  }
  const Tile* tile(int tx, int ty) const {
    const int a = tx - tx0_, b = ty - ty0_;
    if (a < 0 || b < 0 || a >= ntx_ || b >= nty_) return nullptr;
    return tiles_[static_cast<std::size_t>(b) * ntx_ + a].get();
  }
  // The tile for writing: created when missing, cloned when shared. The table must cover it.
  Tile* writableTile(int tx, int ty);
  // Grows the table to cover the tiles [tx0, tx1] x [ty0, ty1].
  void ensureTiles(int tx0, int ty0, int tx1, int ty1);

  // The probability of log-odds l (tabulated: exp was too slow for the matching query).
  float probabilityOf(float l) const {
    const int k = static_cast<int>((l + prob_lim_) * prob_scale_ + 0.5f);
    return (*prob_table_)[std::clamp(k, 0, kProbTableSize)];
  }
  static constexpr int kProbTableSize = 4096;
  // The largest log-odds in the 2^level x 2^level block of coarse cell (ci, cj); 0 if unknown.
  float blockLogOdds(int ci, int cj, int level) const;

  double resolution_;
  double inv_resolution_;
  float prob_lim_, prob_scale_;
  std::shared_ptr<const std::vector<float>> prob_table_;
  GridUpdateOptions options_;
  float free_delta_, occ_delta_;
  int tx0_ = 0, ty0_ = 0, ntx_ = 0, nty_ = 0;  // the table covers tiles [tx0, tx0+ntx) x ...
  std::vector<std::shared_ptr<const Tile>> tiles_;
};

}  // namespace lidarmap::slam
