#include "costmap/costmap_2d.h"

#include <algorithm>
#include <cassert>
#include <climits>
#include <cmath>
#include <cstring>

#include "costmap/raytrace.h"

namespace lidarmap::costmap {

namespace {

// floor(v) as an int, saturated so that a far-away point cannot overflow.
int floorToInt(double v) {
  if (!(v > INT_MIN / 2)) return INT_MIN / 2;
  if (!(v < INT_MAX / 2)) return INT_MAX / 2;
  return static_cast<int>(std::floor(v));
}

}  // namespace

Costmap2D::Costmap2D(int size_x, int size_y, double resolution, double origin_x, double origin_y,
                     uint8_t default_value)
    : default_value_(default_value) {
  resizeMap(size_x, size_y, resolution, origin_x, origin_y);
}

bool Costmap2D::sameGeometry(const Costmap2D& o) const {
  const double tol = 1e-3 * resolution_;
  return size_x_ == o.size_x_ && size_y_ == o.size_y_ &&
         std::abs(resolution_ - o.resolution_) <= 1e-9 * resolution_ &&
         std::abs(origin_x_ - o.origin_x_) <= tol && std::abs(origin_y_ - o.origin_y_) <= tol;
}

void Costmap2D::mapToWorld(int mx, int my, double& wx, double& wy) const {
  wx = origin_x_ + (mx + 0.5) * resolution_;
  wy = origin_y_ + (my + 0.5) * resolution_;
}

bool Costmap2D::worldToMap(double wx, double wy, int& mx, int& my) const {
  const int x = floorToInt((wx - origin_x_) / resolution_);
  const int y = floorToInt((wy - origin_y_) / resolution_);
  if (!contains(x, y)) return false;
  mx = x;
  my = y;
  return true;
}

void Costmap2D::worldToMapNoBounds(double wx, double wy, int& mx, int& my) const {
  mx = floorToInt((wx - origin_x_) / resolution_);
  my = floorToInt((wy - origin_y_) / resolution_);
}

void Costmap2D::worldToMapEnforceBounds(double wx, double wy, int& mx, int& my) const {
  worldToMapNoBounds(wx, wy, mx, my);
  mx = std::clamp(mx, 0, std::max(0, size_x_ - 1));
  my = std::clamp(my, 0, std::max(0, size_y_ - 1));
}

int Costmap2D::cellDistance(double world_distance) const {
  return static_cast<int>(std::max(0.0, std::ceil(world_distance / resolution_)));
}

void Costmap2D::resetMap(int x0, int y0, int xn, int yn) {
  x0 = std::max(0, x0);
  y0 = std::max(0, y0);
  xn = std::min(size_x_, xn);
  yn = std::min(size_y_, yn);
  if (xn <= x0 || yn <= y0) return;
  const std::size_t len = static_cast<std::size_t>(xn - x0);
  for (int y = y0; y < yn; ++y) std::memset(&cells_[index(x0, y)], default_value_, len);
}

void Costmap2D::resizeMap(int size_x, int size_y, double resolution, double origin_x,
                          double origin_y) {
  assert(size_x >= 0 && size_y >= 0 && resolution > 0.0);
  size_x_ = std::max(0, size_x);
  size_y_ = std::max(0, size_y);
  resolution_ = resolution;
  origin_x_ = origin_x;
  origin_y_ = origin_y;
  cells_.assign(static_cast<std::size_t>(size_x_) * static_cast<std::size_t>(size_y_),
                default_value_);
}

void Costmap2D::updateOrigin(double new_origin_x, double new_origin_y) {
  const int cell_ox = floorToInt((new_origin_x - origin_x_) / resolution_);
  const int cell_oy = floorToInt((new_origin_y - origin_y_) / resolution_);
  if (cell_ox == 0 && cell_oy == 0) return;
  std::vector<uint8_t> moved(cells_.size(), default_value_);
  // Old cell (x, y) becomes new cell (x - cell_ox, y - cell_oy).
  const int x_begin = std::max(0, cell_ox), x_end = std::min(size_x_, size_x_ + cell_ox);
  const int y_begin = std::max(0, cell_oy), y_end = std::min(size_y_, size_y_ + cell_oy);
  if (x_end > x_begin) {
    const std::size_t len = static_cast<std::size_t>(x_end - x_begin);
    for (int y = y_begin; y < y_end; ++y) {
      std::memcpy(&moved[index(x_begin - cell_ox, y - cell_oy)], &cells_[index(x_begin, y)], len);
    }
  }
  cells_.swap(moved);
  origin_x_ += cell_ox * resolution_;
  origin_y_ += cell_oy * resolution_;
}

Costmap2D Costmap2D::window(int x0, int y0, int xn, int yn) const {
  x0 = std::clamp(x0, 0, size_x_);
  y0 = std::clamp(y0, 0, size_y_);
  xn = std::clamp(xn, x0, size_x_);
  yn = std::clamp(yn, y0, size_y_);
  Costmap2D out(xn - x0, yn - y0, resolution_, origin_x_ + x0 * resolution_,
                origin_y_ + y0 * resolution_, default_value_);
  const std::size_t len = static_cast<std::size_t>(xn - x0);
  for (int y = y0; y < yn && len > 0; ++y) {
    std::memcpy(&out.cells_[out.index(0, y - y0)], &cells_[index(x0, y)], len);
  }
  return out;
}

bool Costmap2D::copyCostmapWindow(const Costmap2D& map, double win_origin_x, double win_origin_y,
                                  double win_size_x, double win_size_y) {
  if (this == &map) return false;
  int lx = 0, ly = 0, ux = 0, uy = 0;
  if (!map.worldToMap(win_origin_x, win_origin_y, lx, ly) ||
      !map.worldToMap(win_origin_x + win_size_x, win_origin_y + win_size_y, ux, uy)) {
    return false;
  }
  *this = map.window(lx, ly, ux, uy);
  return true;
}

void Costmap2D::convexFillCells(const std::vector<Point2D>& polygon,
                                std::vector<std::size_t>& cells) const {
  cells.clear();
  if (polygon.size() < 3 || size_x_ == 0 || size_y_ == 0) return;
  // Outline cells, which may lie outside the map; then per column the span between the lowest
  // and the highest outline cell.
  int min_x = INT_MAX, max_x = INT_MIN;
  std::vector<int> vx(polygon.size()), vy(polygon.size());
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    worldToMapNoBounds(polygon[k].x, polygon[k].y, vx[k], vy[k]);
    min_x = std::min(min_x, vx[k]);
    max_x = std::max(max_x, vx[k]);
  }
  const int width = max_x - min_x + 1;
  if (width <= 0 || width > 4 * (size_x_ + size_y_) + 16) return;  // degenerate or absurd
  std::vector<int> lo(static_cast<std::size_t>(width), INT_MAX);
  std::vector<int> hi(static_cast<std::size_t>(width), INT_MIN);
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const std::size_t n = (k + 1) % polygon.size();
    bresenhamLine(vx[k], vy[k], vx[n], vy[n], [&](int x, int y) {
      const std::size_t c = static_cast<std::size_t>(x - min_x);
      lo[c] = std::min(lo[c], y);
      hi[c] = std::max(hi[c], y);
      return true;
    });
  }
  for (int x = std::max(min_x, 0); x <= std::min(max_x, size_x_ - 1); ++x) {
    const std::size_t c = static_cast<std::size_t>(x - min_x);
    const int y0 = std::max(lo[c], 0), y1 = std::min(hi[c], size_y_ - 1);
    for (int y = y0; y <= y1; ++y) cells.push_back(index(x, y));
  }
}

bool Costmap2D::setConvexPolygonCost(const std::vector<Point2D>& polygon, uint8_t cost) {
  if (polygon.size() < 3) return false;
  std::vector<std::size_t> cells;
  convexFillCells(polygon, cells);
  for (std::size_t c : cells) cells_[c] = cost;
  return true;
}

}  // namespace lidarmap::costmap
