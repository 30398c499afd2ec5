#pragma once

#include <vector>

#include "slam/hector_mapper.h"
#include "slam/hector_options.h"
#include "slam/mapper.h"
#include "slam/mapper_registry.h"

namespace lidarmap::slam {

// The Hector-style mapper (slam/hector_mapper.h) as a Mapper, registered as "hector". Its
// options are HectorOptions (hector_mapping's names); the recording's odometry is its prior when
// use_odometry. It keeps the pose it returned for every scan: Hector never rewrites them.
class HectorAdapter : public Mapper {
 public:
  explicit HectorAdapter(const HectorOptions& options) : mapper_(options) {}

  Pose2D process(const LaserScan& scan, const std::optional<Pose2D>& odometry) override {
    const Pose2D pose = mapper_.process(scan, odometry);
    poses_.push_back(pose);
    return pose;
  }
  std::vector<Pose2D> trajectory() const override { return poses_; }
  std::size_t scans() const override { return poses_.size(); }
  const OccupancyGrid& map() const override { return mapper_.map(0); }
  uint64_t mapRevision() const override { return mapper_.stats().map_updates; }
  // map_updates, poor_matches, recoveries, unobservable.
  MapperCounters counters() const override;

  const HectorMapper& hector() const { return mapper_; }

 private:
  HectorMapper mapper_;
  std::vector<Pose2D> poses_;
};

// The registry's entry for "hector".
MapperType hectorMapperType();

}  // namespace lidarmap::slam
