#pragma once

#include <cstdint>
#include <string>

#include "common/result.h"
#include "costmap/costmap_2d.h"
#include "costmap/layer.h"
#include "io/map_file.h"

namespace lidarmap::costmap {

// Options of the static layer, named like costmap_2d's StaticLayer. Defaults here only.
struct StaticLayerOptions {
  bool enabled = true;
  int lethal_cost_threshold = 100;  // map values (0..100) from this up are lethal
  // The map value that means unknown: -1 (nav_msgs), or 0..255 for a map that uses another.
  int unknown_cost_value = -1;
  // Every known value is free or lethal; false scales 0..threshold to 0..254.
  bool trinary_costmap = true;
  // Unknown map cells are unknown in the costmap (false: free).
  bool track_unknown_space = true;
  // Combine with max instead of overwriting the master (for a static layer that is not first).
  bool use_maximum = false;
};

// Checks ranges; the message names the option.
Status validate(const StaticLayerOptions& options);

// The costs of a map: a loaded map file or the live SLAM map (through trinaryMap). Without a
// rolling window the master takes the map's size, resolution and origin; in a rolling window the
// layer copies the part of the map under the window on every update.
class StaticLayer : public Layer {
 public:
  explicit StaticLayer(StaticLayerOptions options = {}, std::string name = "static");

  const StaticLayerOptions& options() const { return options_; }

  // Replaces the map (values -1 unknown, 0..100). Fails, leaving the old map, for an empty map
  // or a rotated one (origin yaw != 0: costmap_2d ignores the yaw, which would put every
  // obstacle in the wrong place).
  Status setMap(const io::OccupancyMap& map);
  bool hasMap() const { return has_map_; }

  // costmap_2d's interpretValue: a map value read as unsigned char (so -1 is 255) to a cost.
  //   == unknown_cost_value  -> 255 if track_unknown_space, else 0
  //   >= lethal_cost_threshold -> 254
  //   else trinary_costmap -> 0, or value / threshold * 254 truncated
  uint8_t interpretValue(uint8_t value) const;

  void updateBounds(double robot_x, double robot_y, double robot_yaw, double* min_x, double* min_y,
                    double* max_x, double* max_y) override;
  void updateCosts(Costmap2D& master, int min_i, int min_j, int max_i, int max_j) override;
  void reset() override;
  // The map's costs, in the map's own geometry.
  const Costmap2D* grid() const override { return &grid_; }

 protected:
  void onInitialize() override;

 private:
  void resizeParent();

  StaticLayerOptions options_;
  Costmap2D grid_;
  bool has_map_ = false;
  bool has_updated_data_ = false;
};

// A map of occupancy percentages (the live SLAM map: -1 unknown, 0..100) with the trinary rule
// of a map_server save and load (io/map_file.h): percent <= round(100 * free_thresh) -> 0,
// >= round(100 * occupied_thresh) -> 100, else and unknown -> -1. So the costmap of the live map
// equals the costmap of the map file saved from it. The costmap takes plain maps, not the
// mapper's grid: it need not know how a mapper keeps its map.
io::OccupancyMap trinaryMap(io::OccupancyMap percent, double occupied_thresh = 0.65,
                            double free_thresh = 0.25);

}  // namespace lidarmap::costmap
