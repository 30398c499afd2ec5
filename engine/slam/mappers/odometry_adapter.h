#pragma once

#include <optional>
#include <vector>

#include "slam/hector_options.h"
#include "slam/mapper.h"
#include "slam/mapper_registry.h"
#include "slam/occupancy_grid.h"
#include "slam/scan_matcher_odometry.h"

namespace lidarmap::slam {

// The odometry mapper's options: the laser odometry's (laser_scan_matcher's names: its options
// files) and the grid its scans are integrated into, which works as Hector's does (its names and
// its defaults, so that the two compare on the same map; no file sets them).
struct OdometryMapperOptions {
  ScanMatcherOdometryOptions matcher;
  double map_resolution = HectorOptions{}.map_resolution;  // m/cell
  double update_factor_free = HectorOptions{}.update_factor_free;
  double update_factor_occupied = HectorOptions{}.update_factor_occupied;
  double map_update_distance_thresh = HectorOptions{}.map_update_distance_thresh;  // m
  double map_update_angle_thresh = HectorOptions{}.map_update_angle_thresh;        // rad
  double laser_min_dist = HectorOptions{}.laser_min_dist;                          // m
  double laser_max_dist = HectorOptions{}.laser_max_dist;                          // m
  // The recording's odometry increment as the matcher's prior (else constant velocity).
  bool use_odometry = HectorOptions{}.use_odometry;
};

// Laser odometry alone (keyframe ICP, slam/scan_matcher_odometry.h) as a Mapper, registered as
// "odometry", to compare the mappers against: its scans go into a grid at the odometry poses
// after the robot moved map_update_distance_thresh or turned map_update_angle_thresh.
class OdometryAdapter : public Mapper {
 public:
  explicit OdometryAdapter(const OdometryMapperOptions& options);

  Pose2D process(const LaserScan& scan, const std::optional<Pose2D>& odometry) override;
  std::vector<Pose2D> trajectory() const override { return poses_; }
  std::size_t scans() const override { return poses_.size(); }
  const OccupancyGrid& map() const override { return grid_; }
  uint64_t mapRevision() const override { return map_updates_; }
  // keyframes, failed, not_converged.
  MapperCounters counters() const override;

  const ScanMatcherOdometry& matcher() const { return matcher_; }

 private:
  const OdometryMapperOptions options_;
  ScanMatcherOdometry matcher_;
  OccupancyGrid grid_;
  std::vector<Pose2D> poses_;
  std::optional<Pose2D> last_odometry_, last_update_;
  uint64_t map_updates_ = 0;
};

// Checks ranges (the grid's as validate(HectorOptions) does); the message names the option.
Status validate(const OdometryMapperOptions& o);

// The registry's entry for "odometry".
MapperType odometryMapperType();

}  // namespace lidarmap::slam
