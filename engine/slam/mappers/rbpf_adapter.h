#pragma once

#include <memory>
#include <vector>

#include "slam/mapper.h"
#include "slam/mapper_registry.h"
#include "slam/particle_filter_mapper.h"
#include "slam/rbpf_odometry.h"
#include "slam/rbpf_options.h"
#include "slam/scan_matcher_odometry.h"

namespace lidarmap::slam {

// The rbpf mapper's options: the filter's (gmapping's names: its options files), where its
// odometry comes from, and the laser odometry of that chain (its defaults; no file sets them).
struct RbpfMapperOptions {
  RbpfOptions filter;
  RbpfOdometrySource odometry_source = RbpfOdometrySource::kAuto;
  ScanMatcherOdometryOptions laser;
};

// The particle filter (slam/particle_filter_mapper.h) on its odometry chain (slam/rbpf_odometry.h)
// as a Mapper, registered as "rbpf": each scan goes through the chain (laser odometry seeded with
// the recording's wheel odometry, by default) and the filter gets the chain's pose. The
// trajectory is the best particle's history, rewritten by every filter update; the map is the
// best particle's, copied into an OccupancyGrid when asked for after an update.
class RbpfAdapter : public Mapper {
 public:
  explicit RbpfAdapter(const RbpfMapperOptions& options);

  Pose2D process(const LaserScan& scan, const std::optional<Pose2D>& odometry) override;
  std::vector<Pose2D> trajectory() const override { return filter_.trajectory(); }
  std::size_t scans() const override { return filter_.stats().scans; }
  const OccupancyGrid& map() const override;
  uint64_t mapRevision() const override { return filter_.stats().updates; }
  // particles, resamplings, updates, odometry, wheel_fallbacks, map_memory_mb.
  MapperCounters counters() const override;
  // Every particle's pose; the best particle's index.
  int hypotheses(std::vector<Pose2D>* poses) const override;

  const ParticleFilterMapper& filter() const { return filter_; }
  const RbpfOdometry& odometry() const { return odometry_; }

 private:
  ParticleFilterMapper filter_;
  RbpfOdometry odometry_;
  mutable std::unique_ptr<OccupancyGrid> grid_;  // the best particle's map as of
  mutable uint64_t grid_revision_ = 0;           // this mapRevision()
};

// The registry's entry for "rbpf".
MapperType rbpfMapperType();

}  // namespace lidarmap::slam
