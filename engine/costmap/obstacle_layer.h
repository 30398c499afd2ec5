#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/result.h"
#include "costmap/cost_combination.h"
#include "costmap/costmap_2d.h"
#include "costmap/layer.h"
#include "geometry/pose2d.h"
#include "scan/laser_scan.h"

namespace lidarmap::costmap {

// Options of the obstacle layer, named like costmap_2d's ObstacleLayer and its observation
// source (nav2's names for the range limits: obstacle_max_range is obstacle_range,
// raytrace_max_range is raytrace_range). Defaults here only.
struct ObstacleLayerOptions {
  bool enabled = true;
  double obstacle_range = 2.5;      // m; endpoints at this distance or farther are not marked
  double obstacle_min_range = 0.0;  // m; endpoints nearer than this are not marked
  double raytrace_range = 3.0;      // m; beams clear free space up to this distance
  double raytrace_min_range = 0.0;  // m; clearing starts this far from the sensor
  bool marking = true;
  // costmap_2d's observation sources default to clearing: false and every laser configuration
  // sets it to true; this layer has one source, the laser, so true is the default here.
  bool clearing = true;
  // No-return beams (range 0 or infinite) clear free space along raytrace_range.
  bool inf_is_valid = false;
  // The cells under the robot's footprint are cleared in this layer's grid on every update.
  bool footprint_clearing_enabled = true;
  CombinationMethod combination_method = CombinationMethod::kMaximum;
  // Unseen cells are unknown (255) rather than free (0); unset: as the costmap
  // (CostmapOptions::track_unknown_space).
  std::optional<bool> track_unknown_space;
};

// Checks ranges; the message names the option.
Status validate(const ObstacleLayerOptions& options);

// Obstacles from laser scans, in a grid of its own with the master's geometry (costmap_2d's
// ObstacleLayer with one LaserScan source). Each update takes the scans queued since the last
// one, in order, and for each:
//   - clears: every cell the beam passes through (raytrace.h's traverseSegment, from the
//     sensor's true position) up to the endpoint's cell, which is left as it is, or up to
//     raytrace_range, and for a no-return beam with inf_is_valid along raytrace_range; a beam
//     leaving the map is cut at its edge. costmap_2d draws a Bresenham line between the sensor's
//     and the endpoint's cell centres instead, which can pass beside a cell the beam crosses and
//     leave a moving person's old cells lethal;
//   - marks: the endpoint cell of every valid beam nearer than obstacle_range lethal.
// So a person who walks away is cleared by the beams that now pass through where they stood.
// Then the footprint at the robot's pose is cleared (footprint_clearing_enabled) and the grid is
// combined into the master with combination_method. Beams that are invalid and not no-returns
// (outside [range_min, range_max]) are ignored and counted.
class ObstacleLayer : public Layer {
 public:
  explicit ObstacleLayer(ObstacleLayerOptions options = {}, std::string name = "obstacle");

  const ObstacleLayerOptions& options() const { return options_; }

  // Queues a scan for the next update. The ranges are in the sensor's frame (x forward, angles
  // counter-clockwise); sensor_pose is the sensor's pose in the costmap's frame (metres,
  // radians). At most kMaxPendingScans wait; older ones are dropped and counted.
  void addScan(const LaserScan& scan, const Pose2D& sensor_pose);
  std::size_t pendingScans() const { return pending_.size(); }
  static constexpr std::size_t kMaxPendingScans = 64;

  void updateBounds(double robot_x, double robot_y, double robot_yaw, double* min_x, double* min_y,
                    double* max_x, double* max_y) override;
  void updateCosts(Costmap2D& master, int min_i, int min_j, int max_i, int max_j) override;
  // Takes the master's geometry; what lies in both the old and the new extent is kept.
  void matchSize() override;
  void reset() override;
  const Costmap2D* grid() const override { return &grid_; }

  // The footprint polygon (costmap frame) the last update cleared.
  const std::vector<Point2D>& transformedFootprint() const { return transformed_footprint_; }

  struct Stats {
    uint64_t scans = 0;           // scans taken into the grid
    uint64_t dropped_scans = 0;   // queued scans dropped because too many waited
    uint64_t marked_points = 0;   // endpoints marked lethal
    uint64_t cleared_beams = 0;   // beams ray-traced
    uint64_t ignored_beams = 0;   // beams out of [range_min, range_max] (not no-returns)
    uint64_t sensor_outside = 0;  // scans whose sensor lay outside the map (no clearing)
  };
  const Stats& stats() const { return stats_; }

 private:
  struct Observation {
    LaserScan scan;
    Pose2D pose;
  };
  void takeScan(const Observation& obs, double* min_x, double* min_y, double* max_x, double* max_y);
  uint8_t defaultValue() const;

  ObstacleLayerOptions options_;
  Costmap2D grid_;
  std::vector<Observation> pending_;
  std::vector<Point2D> transformed_footprint_;
  std::vector<Point2D> dirs_;  // unit beam directions of the scan being taken
  Stats stats_;
};

}  // namespace lidarmap::costmap
