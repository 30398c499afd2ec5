#pragma once

#include <string>
#include <utility>

#include "costmap/costmap_2d.h"

namespace lidarmap::costmap {

class LayeredCostmap;

// One layer of a LayeredCostmap, updated in two passes each cycle (costmap_2d's contract):
//
//   1. updateBounds: the layer takes in its new data and grows the box (world metres, the
//      costmap's frame) to cover every cell it needs to rewrite. It may only GROW the box: the
//      layers before it need their cells rewritten too. LayeredCostmap counts a shrink as a
//      contract violation and reports it.
//   2. updateCosts: the layer writes its costs into the master grid, inside the cell window
//      [min_i, max_i) x [min_j, max_j) only (upper bounds excluded), which the master has reset
//      to its default value before the first layer.
//
// Layers are called in the order they were added, so order matters: static, then obstacles, then
// inflation, which reads the lethal cells the others have written.
class Layer {
 public:
  explicit Layer(std::string name) : name_(std::move(name)) {}
  virtual ~Layer() = default;
  Layer(const Layer&) = delete;
  Layer& operator=(const Layer&) = delete;

  const std::string& name() const { return name_; }
  bool enabled() const { return enabled_; }
  void setEnabled(bool enabled) { enabled_ = enabled; }

  // Called by LayeredCostmap::addLayer; `parent` outlives the layer's use.
  void initialize(LayeredCostmap* parent) {
    parent_ = parent;
    onInitialize();
  }

  // robot_x, robot_y in metres and robot_yaw in radians, in the costmap's frame.
  virtual void updateBounds(double robot_x, double robot_y, double robot_yaw, double* min_x,
                            double* min_y, double* max_x, double* max_y) = 0;
  virtual void updateCosts(Costmap2D& master, int min_i, int min_j, int max_i, int max_j) = 0;

  // The master grid changed size, resolution or origin (not a rolling-window move).
  virtual void matchSize() {}
  // The robot's footprint changed (LayeredCostmap::setFootprint).
  virtual void onFootprintChanged() {}
  // Forgets what the layer has seen.
  virtual void reset() {}
  // The layer's own grid (for export and display), or null when it has none.
  virtual const Costmap2D* grid() const { return nullptr; }

 protected:
  virtual void onInitialize() {}
  LayeredCostmap* parent_ = nullptr;

 private:
  std::string name_;
  bool enabled_ = true;
};

// Grows [min_x, max_x] x [min_y, max_y] to contain (x, y) (costmap_2d's touch).
inline void touch(double x, double y, double* min_x, double* min_y, double* max_x, double* max_y) {
  if (x < *min_x) *min_x = x;
  if (y < *min_y) *min_y = y;
  if (x > *max_x) *max_x = x;
  if (y > *max_y) *max_y = y;
}

}  // namespace lidarmap::costmap
