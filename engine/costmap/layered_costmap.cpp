#include "costmap/layered_costmap.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace lidarmap::costmap {

namespace {

// Beyond this the grid would not fit in memory (2^30 cells: 1.6 km square at 5 cm).
constexpr double kMaxCells = 1073741824.0;
// Start values of the bounds box: "nothing to update", larger than any map.
constexpr double kNoBound = 1e30;

std::string formatNumber(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6);
  return std::string(buf, r.ptr);
}

std::string formatBox(double x0, double y0, double x1, double y1) {
  auto f = [](double v) {
    return std::abs(v) >= kNoBound ? std::string(v < 0 ? "-inf" : "inf") : formatNumber(v);
  };
  return "[" + f(x0) + ", " + f(y0) + "] - [" + f(x1) + ", " + f(y1) + "]";
}

}  // namespace

int cellsFor(double metres, double resolution) {
  return static_cast<int>(std::floor(metres / resolution + 1e-9));
}

Status validate(const CostmapOptions& o) {
  auto bad = [](const char* key, const std::string& why) {
    return Status::failure(std::string(key) + ": " + why);
  };
  if (!(o.resolution > 0.0 && o.resolution <= 10.0)) {
    return bad("resolution", "must be a positive number of metres per cell (at most 10)");
  }
  if (!(o.width > 0.0) || cellsFor(o.width, o.resolution) < 1) {
    return bad("width", "must be at least one cell (metres)");
  }
  if (!(o.height > 0.0) || cellsFor(o.height, o.resolution) < 1) {
    return bad("height", "must be at least one cell (metres)");
  }
  if (double(cellsFor(o.width, o.resolution)) * cellsFor(o.height, o.resolution) > kMaxCells) {
    return bad("width", "width x height / resolution^2 exceeds 2^30 cells");
  }
  if (!std::isfinite(o.origin_x)) return bad("origin_x", "must be a finite number");
  if (!std::isfinite(o.origin_y)) return bad("origin_y", "must be a finite number");
  if (!(o.robot_radius > 0.0 && o.robot_radius < 100.0)) {
    return bad("robot_radius", "must be a positive number of metres");
  }
  if (!(std::isfinite(o.footprint_padding) && o.footprint_padding > -1.0 &&
        o.footprint_padding < 10.0)) {
    return bad("footprint_padding", "must be a number of metres in (-1, 10)");
  }
  if (!o.footprint.empty()) {
    if (Result<Footprint> f = Footprint::fromPolygon(o.footprint, o.footprint_padding); !f) {
      return bad("footprint", f.error());
    }
  }
  return Status::success();
}

Footprint footprintFrom(const CostmapOptions& o) {
  if (!o.footprint.empty()) {
    if (Result<Footprint> f = Footprint::fromPolygon(o.footprint, o.footprint_padding)) return *f;
  }
  return Footprint::fromRadius(o.robot_radius, o.footprint_padding);
}

LayeredCostmap::LayeredCostmap(const CostmapOptions& options)
    : options_(options), footprint_(footprintFrom(options)) {
  master_.setDefaultValue(options_.track_unknown_space ? kNoInformation : kFreeSpace);
  const int sx = std::max(1, cellsFor(options_.width, options_.resolution));
  const int sy = std::max(1, cellsFor(options_.height, options_.resolution));
  master_.resizeMap(sx, sy, options_.resolution, options_.origin_x, options_.origin_y);
}

void LayeredCostmap::addLayer(std::shared_ptr<Layer> layer) {
  if (!layer) return;
  layers_.push_back(layer);
  layer->initialize(this);
  layer->matchSize();
  layer->onFootprintChanged();
}

Layer* LayeredCostmap::layer(const std::string& name) const {
  for (const auto& l : layers_) {
    if (l->name() == name) return l.get();
  }
  return nullptr;
}

void LayeredCostmap::resizeMap(int size_x, int size_y, double resolution, double origin_x,
                               double origin_y) {
  master_.resizeMap(size_x, size_y, resolution, origin_x, origin_y);
  for (const auto& l : layers_) l->matchSize();
  ++version_;
}

void LayeredCostmap::reset() {
  master_.resetMap();
  for (const auto& l : layers_) l->reset();
  ++version_;
}

void LayeredCostmap::setFootprint(const Footprint& footprint) {
  footprint_ = footprint;
  for (const auto& l : layers_) l->onFootprintChanged();
}

void LayeredCostmap::lastBounds(double& min_x, double& min_y, double& max_x, double& max_y) const {
  min_x = min_x_;
  min_y = min_y_;
  max_x = max_x_;
  max_y = max_y_;
}

void LayeredCostmap::warn(std::string message) {
  if (warnings_.size() < kMaxWarnings) warnings_.push_back(std::move(message));
}

void LayeredCostmap::updateMap(double robot_x, double robot_y, double robot_yaw) {
  if (options_.rolling_window) {
    master_.updateOrigin(robot_x - master_.sizeInMetersX() / 2.0,
                         robot_y - master_.sizeInMetersY() / 2.0);
  }
  ++update_count_;
  last_window_ = Window{};
  min_x_ = min_y_ = kNoBound;
  max_x_ = max_y_ = -kNoBound;
  if (layers_.empty()) return;

  for (const auto& l : layers_) {
    if (!l->enabled()) continue;
    const double px0 = min_x_, py0 = min_y_, px1 = max_x_, py1 = max_y_;
    l->updateBounds(robot_x, robot_y, robot_yaw, &min_x_, &min_y_, &max_x_, &max_y_);
    if (min_x_ > px0 || min_y_ > py0 || max_x_ < px1 || max_y_ < py1) {
      ++bounds_shrinks_;
      warn("layer '" + l->name() + "' shrank the update bounds from " +
           formatBox(px0, py0, px1, py1) + " to " + formatBox(min_x_, min_y_, max_x_, max_y_) +
           " (updateBounds may only grow them)");
    }
  }
  if (!(max_x_ >= min_x_ && max_y_ >= min_y_)) return;  // nothing to rewrite
  if (max_x_ < master_.originX() || max_y_ < master_.originY() ||
      min_x_ >= master_.originX() + master_.sizeInMetersX() ||
      min_y_ >= master_.originY() + master_.sizeInMetersY()) {
    return;  // the box lies outside the map
  }

  int x0 = 0, y0 = 0, xn = 0, yn = 0;
  master_.worldToMapEnforceBounds(min_x_, min_y_, x0, y0);
  master_.worldToMapEnforceBounds(max_x_, max_y_, xn, yn);
  xn = std::min(master_.sizeX(), xn + 1);
  yn = std::min(master_.sizeY(), yn + 1);
  if (xn <= x0 || yn <= y0) return;

  master_.resetMap(x0, y0, xn, yn);
  for (const auto& l : layers_) {
    if (l->enabled()) l->updateCosts(master_, x0, y0, xn, yn);
  }
  last_window_ = Window{x0, y0, xn, yn};
  ++version_;
}

}  // namespace lidarmap::costmap
