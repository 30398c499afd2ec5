#include "costmap/static_layer.h"

#include <algorithm>
#include <cmath>

#include "costmap/cost_combination.h"
#include "costmap/layered_costmap.h"

namespace lidarmap::costmap {

Status validate(const StaticLayerOptions& o) {
  if (o.lethal_cost_threshold < 0 || o.lethal_cost_threshold > 100) {
    return Status::failure("lethal_cost_threshold: must be 0..100");
  }
  if (o.unknown_cost_value < -1 || o.unknown_cost_value > 255) {
    return Status::failure("unknown_cost_value: must be -1..255");
  }
  return Status::success();
}

StaticLayer::StaticLayer(StaticLayerOptions options, std::string name)
    : Layer(std::move(name)), options_(options) {
  setEnabled(options_.enabled);
}

uint8_t StaticLayer::interpretValue(uint8_t value) const {
  const uint8_t unknown = static_cast<uint8_t>(options_.unknown_cost_value & 0xFF);
  if (value == unknown) return options_.track_unknown_space ? kNoInformation : kFreeSpace;
  if (value >= options_.lethal_cost_threshold) return kLethalObstacle;
  if (options_.trinary_costmap) return kFreeSpace;
  const double scale = static_cast<double>(value) / options_.lethal_cost_threshold;
  return static_cast<uint8_t>(scale * kLethalObstacle);
}

Status StaticLayer::setMap(const io::OccupancyMap& map) {
  if (map.width <= 0 || map.height <= 0 || !(map.resolution > 0.0) ||
      map.data.size() !=
          static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height)) {
    return Status::failure("static layer: the map is empty or its size does not match its data");
  }
  if (std::abs(map.origin_yaw) > 1e-9) {
    return Status::failure("static layer: maps with a rotated origin (yaw " +
                           std::to_string(map.origin_yaw) +
                           " rad) are not supported; save the map with yaw 0");
  }
  grid_.setDefaultValue(options_.track_unknown_space ? kNoInformation : kFreeSpace);
  grid_.resizeMap(map.width, map.height, map.resolution, map.origin_x, map.origin_y);
  // A table over the 256 byte values: the same interpretation for every cell.
  uint8_t table[256];
  for (int v = 0; v < 256; ++v) table[v] = interpretValue(static_cast<uint8_t>(v));
  uint8_t* out = grid_.data();
  for (std::size_t k = 0; k < map.data.size(); ++k)
    out[k] = table[static_cast<uint8_t>(map.data[k])];
  has_map_ = true;
  has_updated_data_ = true;
  resizeParent();
  return Status::success();
}

void StaticLayer::onInitialize() { resizeParent(); }

void StaticLayer::resizeParent() {
  if (!parent_ || !has_map_ || parent_->isRolling()) return;
  const Costmap2D& m = parent_->costmap();
  if (!m.sameGeometry(grid_)) {
    parent_->resizeMap(grid_.sizeX(), grid_.sizeY(), grid_.resolution(), grid_.originX(),
                       grid_.originY());
  }
}

void StaticLayer::reset() { has_updated_data_ = has_map_; }

void StaticLayer::updateBounds(double, double, double, double* min_x, double* min_y, double* max_x,
                               double* max_y) {
  if (!has_map_) return;
  const bool rolling = parent_ && parent_->isRolling();
  if (!rolling && !has_updated_data_) return;
  // The whole map: once after a new map, and on every update in a rolling window (costmap_2d).
  touch(grid_.originX(), grid_.originY(), min_x, min_y, max_x, max_y);
  touch(grid_.originX() + grid_.sizeInMetersX(), grid_.originY() + grid_.sizeInMetersY(), min_x,
        min_y, max_x, max_y);
  has_updated_data_ = false;
}

void StaticLayer::updateCosts(Costmap2D& master, int min_i, int min_j, int max_i, int max_j) {
  if (!has_map_) return;
  if (master.sameGeometry(grid_)) {
    if (options_.use_maximum) {
      updateWithMax(master, grid_, min_i, min_j, max_i, max_j);
    } else {
      updateWithTrueOverwrite(master, grid_, min_i, min_j, max_i, max_j);
    }
    return;
  }
  // A rolling window (or any other geometry): look each master cell's centre up in the map.
  min_i = std::max(0, min_i);
  min_j = std::max(0, min_j);
  max_i = std::min(master.sizeX(), max_i);
  max_j = std::min(master.sizeY(), max_j);
  for (int j = min_j; j < max_j; ++j) {
    for (int i = min_i; i < max_i; ++i) {
      double wx = 0.0, wy = 0.0;
      master.mapToWorld(i, j, wx, wy);
      int mx = 0, my = 0;
      if (!grid_.worldToMap(wx, wy, mx, my)) continue;
      const uint8_t v = grid_.getCost(mx, my);
      if (!options_.use_maximum) {
        master.setCost(i, j, v);
      } else if (v != kNoInformation) {
        const uint8_t old = master.getCost(i, j);
        if (old == kNoInformation || old < v) master.setCost(i, j, v);
      }
    }
  }
}

io::OccupancyMap trinaryMap(io::OccupancyMap map, double occupied_thresh, double free_thresh) {
  const long occ = std::lround(100.0 * occupied_thresh);
  const long free = std::lround(100.0 * free_thresh);
  for (int8_t& v : map.data) {
    if (v < 0 || v > 100) {
      v = io::OccupancyMap::kUnknown;
    } else if (v <= free) {
      v = io::OccupancyMap::kFree;
    } else if (v >= occ) {
      v = io::OccupancyMap::kOccupied;
    } else {
      v = io::OccupancyMap::kUnknown;
    }
  }
  return map;
}

}  // namespace lidarmap::costmap
