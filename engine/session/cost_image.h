#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "costmap/costmap_2d.h"

namespace lidarmap::session {

// An immutable copy of one costmap grid for viewers: raw costs (costmap/cost_values.h: 0 free,
// 1..252 inflated, 253 inscribed, 254 lethal, 255 unknown), row-major from the bottom row like
// MapImage. Map frame, metres. `revision` grows with each new image of the same layer.
struct CostImage {
  int width = 0;             // cells
  int height = 0;            // cells
  double resolution = 0.05;  // m per cell
  double origin_x = 0.0;     // m: the outer corner of cell (0, 0)
  double origin_y = 0.0;
  std::vector<uint8_t> costs;  // width * height
  uint64_t revision = 0;

  uint8_t at(int x, int y) const {
    return costs[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                 static_cast<std::size_t>(x)];
  }
  // Cells whose cost lies in [lo, hi].
  std::size_t count(uint8_t lo, uint8_t hi) const;

  static CostImage fromCostmap(const costmap::Costmap2D& grid, uint64_t revision);
};

// The layers of the session's costmap as one value. A layer the costmap does not have is null.
enum class CostLayer { kStatic = 0, kObstacle, kInflation, kMaster };
inline constexpr std::size_t kCostLayerCount = 4;

struct CostmapImages {
  // Indexed by CostLayer. An image is shared with the previous CostmapImages when its layer did
  // not change (compare the pointers, or the revisions).
  std::array<std::shared_ptr<const CostImage>, kCostLayerCount> layers;
  uint64_t revision = 0;  // of this set; grows with every costmap update that was published

  // The inflation options in force when the images were made.
  double inflation_radius = 0.0;     // m
  double cost_scaling_factor = 0.0;  // 1/m
  double inscribed_radius = 0.0;     // m, of the padded footprint
  double update_ms = 0.0;            // wall time of the last updateMap, ms

  const std::shared_ptr<const CostImage>& layer(CostLayer l) const {
    return layers[static_cast<std::size_t>(l)];
  }
};

}  // namespace lidarmap::session
