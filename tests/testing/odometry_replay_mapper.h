#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "slam/mapper.h"
#include "slam/mapper_registry.h"

namespace lidarmap::testing {

// The options of the test mapper below; its own YAML names, strict like every options file.
struct OdometryReplayOptions {
  double resolution = 0.05;  // m/cell
  int map_every = 1;         // every N-th scan goes into the map (1..100)
  // At this scan (1-based; 0: never) the mapper rewrites its whole history, every pose moved by
  // rewrite_shift m along x, and rebuilds its map from the moved poses: what a pose graph does
  // after a loop closure, for the tests of the pipeline's rewritten trajectories.
  int rewrite_at = 0;
  double rewrite_shift = 1.0;  // m
};

// A mapper that exists only in the tests, to prove that a new mapper is one registry entry: it
// gives each scan the recording's odometry pose (relative to the first scan's; a scan without
// odometry keeps the last pose) and integrates every map_every-th scan into a grid there.
// Registered as kOdometryReplayMapper by registerOdometryReplayMapper().
class OdometryReplayMapper : public slam::Mapper {
 public:
  explicit OdometryReplayMapper(const OdometryReplayOptions& options);

  Pose2D process(const LaserScan& scan, const std::optional<Pose2D>& odometry) override;
  std::vector<Pose2D> trajectory() const override { return poses_; }
  std::size_t scans() const override { return poses_.size(); }
  const slam::OccupancyGrid& map() const override { return grid_; }
  uint64_t mapRevision() const override { return revision_; }
  // integrated, rewrites.
  slam::MapperCounters counters() const override;

 private:
  void integrate(const LaserScan& scan, const Pose2D& pose);

  const OdometryReplayOptions options_;
  slam::OccupancyGrid grid_;
  std::vector<Pose2D> poses_;
  std::vector<LaserScan> mapped_;       // the scans in the map (to rebuild it)
  std::vector<std::size_t> mapped_at_;  // their indices in poses_
  std::optional<Pose2D> first_odometry_;
  Pose2D last_;
  uint64_t revision_ = 0;
  uint64_t rewrites_ = 0;
};

inline const char* const kOdometryReplayMapper = "test-odometry-replay";

// Registers the test mapper in slam::MapperRegistry::global() (once; later calls do nothing).
void registerOdometryReplayMapper();

}  // namespace lidarmap::testing
