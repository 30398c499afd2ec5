#include "measure/wall_snap.h"

#include <algorithm>
#include <cmath>

namespace lidarmap::measure {

std::optional<MapPoint> snapToWall(const GridView& g, const MapPoint& p,
                                   const SnapOptions& options) {
  if (!g.cells || g.width <= 0 || g.height <= 0 || !(g.resolution > 0.0) || !std::isfinite(p.x) ||
      !std::isfinite(p.y) || !(options.radius >= 0.0))
    return std::nullopt;
  const double r = g.resolution;
  // The cells whose centres can lie within the radius, clipped to the grid.
  const double fx = (p.x - g.origin_x) / r - 0.5, fy = (p.y - g.origin_y) / r - 0.5;
  const double reach = options.radius / r;
  const double lo_x = std::floor(fx - reach), hi_x = std::ceil(fx + reach);
  const double lo_y = std::floor(fy - reach), hi_y = std::ceil(fy + reach);
  if (hi_x < 0 || hi_y < 0 || lo_x >= g.width || lo_y >= g.height) return std::nullopt;
  const int x0 = static_cast<int>(std::max(0.0, lo_x));
  const int x1 = static_cast<int>(std::min<double>(g.width - 1, hi_x));
  const int y0 = static_cast<int>(std::max(0.0, lo_y));
  const int y1 = static_cast<int>(std::min<double>(g.height - 1, hi_y));
  const double limit = options.radius * options.radius;
  double best = limit;
  std::optional<MapPoint> found;
  for (int y = y0; y <= y1; ++y) {
    const int8_t* row = g.cells + static_cast<std::size_t>(y) * static_cast<std::size_t>(g.width);
    const double cy = g.origin_y + (y + 0.5) * r;
    for (int x = x0; x <= x1; ++x) {
      // Unknown (-1, any negative value) is never a wall, whatever the threshold.
      if (row[x] < 0 || row[x] < options.occupied_threshold) continue;
      const double cx = g.origin_x + (x + 0.5) * r;
      const double d2 = (cx - p.x) * (cx - p.x) + (cy - p.y) * (cy - p.y);
      if (d2 < best || (!found && d2 <= limit)) {
        best = d2;
        found = MapPoint{cx, cy};
      }
    }
  }
  return found;
}

}  // namespace lidarmap::measure
