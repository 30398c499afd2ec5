#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/result.h"
#include "costmap/costmap_2d.h"
#include "costmap/footprint.h"
#include "costmap/layer.h"

namespace lidarmap::costmap {

// The costmap as a whole, named like costmap_2d's (Costmap2DROS) parameters. Defaults here only.
struct CostmapOptions {
  double resolution = 0.05;  // m/cell
  double width = 10.0;       // m (cells: width / resolution, rounded down)
  double height = 10.0;      // m
  double origin_x = 0.0;     // m, the outer corner of cell (0, 0); unused with rolling_window
  double origin_y = 0.0;
  // A local costmap: width x height metres centred on the robot, moved with it on every update.
  bool rolling_window = false;
  // Cells nobody has seen are unknown (255) rather than free (0).
  bool track_unknown_space = false;
  // The robot's outline (robot frame, metres, unpadded); empty: a circle of robot_radius.
  std::vector<Point2D> footprint;
  double robot_radius = 0.46;       // m
  double footprint_padding = 0.01;  // m
};

// Checks ranges; the message names the option.
Status validate(const CostmapOptions& options);
// The padded footprint the options describe (the polygon when given, else the circle).
Footprint footprintFrom(const CostmapOptions& options);
// Whole cells in `metres` at `resolution`, rounded down (a hair of rounding error tolerated, so
// that 0.3 / 0.1 is 3 cells).
int cellsFor(double metres, double resolution);

// A master grid and the layers that write into it (costmap_2d's LayeredCostmap). updateMap runs
// the two-pass layer contract (layer.h) over the layers in the order they were added and checks
// that no layer shrinks the update box. Not thread-safe: one thread owns it.
class LayeredCostmap {
 public:
  explicit LayeredCostmap(const CostmapOptions& options = {});
  // The layers point back at their costmap: not copyable, not movable.
  LayeredCostmap(const LayeredCostmap&) = delete;
  LayeredCostmap& operator=(const LayeredCostmap&) = delete;

  // Adds a layer after the others; initializes it and tells it the size and footprint.
  void addLayer(std::shared_ptr<Layer> layer);
  const std::vector<std::shared_ptr<Layer>>& layers() const { return layers_; }
  // The layer of that name, or null.
  Layer* layer(const std::string& name) const;

  // One update cycle with the robot at (robot_x, robot_y, robot_yaw) in the costmap's frame
  // (metres, radians): moves a rolling window, collects the layers' bounds, resets the master
  // inside them and lets each layer write its costs.
  void updateMap(double robot_x, double robot_y, double robot_yaw);

  // Forgets everything: the master takes its default value everywhere and every layer is reset;
  // the next updateMap rebuilds what the layers still know (the static map).
  void reset();

  // New master geometry (size in cells, m/cell, origin in m); every layer's matchSize is called.
  void resizeMap(int size_x, int size_y, double resolution, double origin_x, double origin_y);
  void setFootprint(const Footprint& footprint);
  const Footprint& footprint() const { return footprint_; }
  double inscribedRadius() const { return footprint_.inscribedRadius(); }
  double circumscribedRadius() const { return footprint_.circumscribedRadius(); }

  bool isRolling() const { return options_.rolling_window; }
  bool isTrackingUnknown() const { return options_.track_unknown_space; }
  const CostmapOptions& options() const { return options_; }
  Costmap2D& costmap() { return master_; }
  const Costmap2D& costmap() const { return master_; }

  // The cell window [x0, xn) x [y0, yn) that the last updateMap rewrote.
  struct Window {
    int x0 = 0, y0 = 0, xn = 0, yn = 0;
    bool empty() const { return xn <= x0 || yn <= y0; }
  };
  Window lastUpdateWindow() const { return last_window_; }
  // The bounds box (world metres) the layers produced in the last updateMap.
  void lastBounds(double& min_x, double& min_y, double& max_x, double& max_y) const;
  // Incremented by every updateMap that rewrote cells and by resizeMap, so a viewer can skip an
  // unchanged costmap.
  uint64_t version() const { return version_; }
  uint64_t updateCount() const { return update_count_; }

  // How often a layer shrank the update box (a broken layer contract), and the messages naming
  // the layer (the first kMaxWarnings; the count goes on).
  uint64_t boundsShrinkCount() const { return bounds_shrinks_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  static constexpr std::size_t kMaxWarnings = 100;

 private:
  void warn(std::string message);

  const CostmapOptions options_;
  Costmap2D master_;
  Footprint footprint_;
  std::vector<std::shared_ptr<Layer>> layers_;
  Window last_window_;
  double min_x_ = 0.0, min_y_ = 0.0, max_x_ = -1.0, max_y_ = -1.0;
  uint64_t version_ = 0;
  uint64_t update_count_ = 0;
  uint64_t bounds_shrinks_ = 0;
  std::vector<std::string> warnings_;
};

}  // namespace lidarmap::costmap
