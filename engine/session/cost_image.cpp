#include "session/cost_image.h"

#include <algorithm>

namespace lidarmap::session {

std::size_t CostImage::count(uint8_t lo, uint8_t hi) const {
  return static_cast<std::size_t>(std::count_if(
      costs.begin(), costs.end(), [lo, hi](uint8_t c) { return c >= lo && c <= hi; }));
}

CostImage CostImage::fromCostmap(const costmap::Costmap2D& grid, uint64_t revision) {
  CostImage image;
  image.width = grid.sizeX();
  image.height = grid.sizeY();
  image.resolution = grid.resolution();
  image.origin_x = grid.originX();
  image.origin_y = grid.originY();
  image.costs = grid.cells();
  image.revision = revision;
  return image;
}

}  // namespace lidarmap::session
