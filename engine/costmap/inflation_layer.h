#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/result.h"
#include "costmap/bounded_distance.h"
#include "costmap/costmap_2d.h"
#include "costmap/layer.h"

namespace lidarmap::costmap {

// Options of the inflation layer, named like costmap_2d's InflationPlugin (and nav2's
// inflate_around_unknown). Defaults here only.
struct InflationOptions {
  bool enabled = true;
  double inflation_radius = 0.55;  // m; reaches ceil(inflation_radius / resolution) cells
  double cost_scaling_factor =
      10.0;  // 1/m, the decay rate of the cost outside the inscribed radius
  // Unknown cells take any inflated cost > 0 (false: only 253 and 254; else they stay unknown).
  bool inflate_unknown = false;
  // Unknown cells are inflated around as if they were lethal (nav2).
  bool inflate_around_unknown = false;
};

// Checks ranges; the message names the option.
Status validate(const InflationOptions& options);

// The cost of a cell whose centre is `distance` metres from the centre of the nearest lethal
// cell (costmap_2d's InflationLayer::computeCost): 254 at distance 0, 253 up to the inscribed
// radius, else (unsigned char)(252 * exp(-cost_scaling_factor * (distance - inscribed_radius))),
// truncated as a cast truncates. The inflation radius cut-off is not applied here.
uint8_t inflationCost(double distance, double inscribed_radius, double cost_scaling_factor);

// Inflates the lethal cells of the master grid as costmap_2d's InflationLayer: every cell whose
// distance to the nearest lethal cell is at most cell_inflation_radius = ceil(inflation_radius /
// resolution) cells (Costmap2D::cellDistance) gets max(its cost, inflationCost(d)). So the
// inflation reaches up to one cell beyond inflation_radius when the radius is not a whole number
// of cells (0.55 m at 0.1 m/cell: 6 cells = 0.60 m), as costmap_2d's does. d is the exact
// Euclidean distance (cell centres) to the nearest lethal cell (BoundedDistance); costmap_2d's
// wavefront takes the distance to the lethal cell its wave came from, which is not always the
// nearest one (README, "costmap_2d exactness"). An unknown master cell takes the
// inflated cost only as inflate_unknown says.
//
// The inscribed radius is the parent's footprint's. updateBounds grows the box by the cells the
// inflation reaches, joined with the previous cycle's box (so that the inflation around a removed
// obstacle is cleared); updateCosts reads lethal cells up to that radius beyond the window and
// writes only inside it. The first update after a change of options or footprint reinflates the
// whole map.
class InflationLayer : public Layer {
 public:
  explicit InflationLayer(InflationOptions options = {}, std::string name = "inflation");

  const InflationOptions& options() const { return options_; }
  // New options (e.g. from the GUI); the next update reinflates the whole map.
  Status setOptions(const InflationOptions& options);

  void updateBounds(double robot_x, double robot_y, double robot_yaw, double* min_x, double* min_y,
                    double* max_x, double* max_y) override;
  void updateCosts(Costmap2D& master, int min_i, int min_j, int max_i, int max_j) override;
  void matchSize() override;
  void onFootprintChanged() override;
  void reset() override;
  // The inflation costs the last updates computed (before combining with the master).
  const Costmap2D* grid() const override { return &costs_; }

  double inscribedRadius() const { return inscribed_radius_; }
  // The cost at a squared distance of d2 cells^2 from the nearest lethal cell, with the
  // inflation radius cut-off (0 beyond it).
  uint8_t costAtSquaredCells(int64_t d2) const {
    return d2 >= 0 && d2 <= max_d2_ ? cost_by_d2_[static_cast<std::size_t>(d2)] : kFreeSpace;
  }

 private:
  void computeCaches();

  InflationOptions options_;
  double inscribed_radius_ = 0.0;  // m
  double resolution_ = 0.0;        // m/cell the caches were built for
  int cell_radius_ = 0;            // costmap_2d's cell_inflation_radius_: ceil(radius / resolution)
  int64_t max_d2_ = -1;            // cell_radius_^2: the largest d2 (cells^2) inflated
  std::vector<uint8_t> cost_by_d2_;
  bool need_reinflation_ = true;
  double last_min_x_ = 0.0, last_min_y_ = 0.0, last_max_x_ = 0.0, last_max_y_ = 0.0;
  Costmap2D costs_;
  BoundedDistance distance_;
};

}  // namespace lidarmap::costmap
