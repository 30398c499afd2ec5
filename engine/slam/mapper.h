#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geometry/pose2d.h"
#include "scan/laser_scan.h"
#include "slam/occupancy_grid.h"

namespace lidarmap::slam {

// One of a mapper's counters: a `name=value` of the RESULT line of `lidarmap-cli map` and of
// Compare's figures, and an entry of the window's status bar.
struct MapperCounter {
  std::string name;      // the RESULT line's key, e.g. "map_updates"
  std::string value;     // as printed: "787", "laser+wheel", "18.7"
  std::string label;     // the status bar's word for it ("updates"); empty: not shown there
  std::string help;      // what it counts, one line (the status bar's tooltip)
  bool warning = false;  // it says that something went wrong (the status bar marks it)
};
using MapperCounters = std::vector<MapperCounter>;

// "name=value name=value ...", as the RESULT line writes the counters.
std::string formatCounters(const MapperCounters& counters);
// The value of the counter `name`, or nullopt.
std::optional<std::string> counterValue(const MapperCounters& counters, const std::string& name);

// A 2D laser mapper as the mapping pipeline (session/mapping_pipeline.h) runs it for the window,
// `lidarmap-cli map` and Compare alike: one scan at a time, then on request its map, its
// trajectory and its counters. Mappers are made by name from their options through the
// MapperRegistry (slam/mapper_registry.h); nothing outside the registry knows which one runs.
// Deterministic for the same scans and options. Not thread-safe: one thread drives it.
class Mapper {
 public:
  virtual ~Mapper() = default;

  // Maps one scan (robot frame). `odometry`: the recording's odometry pose at that scan (any
  // fixed frame) when it has one; nullopt for a scan without (a live scanner, a log without
  // odometry). Returns the laser's pose in the map frame that the mapper gave the scan.
  virtual Pose2D process(const LaserScan& scan, const std::optional<Pose2D>& odometry) = 0;

  // The laser's pose at every processed scan, oldest first, map frame, as the mapper estimates
  // them now: a mapper may rewrite poses it returned before (the particle filter replaces its
  // history with the best particle's; a pose graph moves its nodes after a loop closure).
  virtual std::vector<Pose2D> trajectory() const = 0;
  // Scans processed (the size of trajectory()).
  virtual std::size_t scans() const = 0;

  // The finest occupancy grid, map frame; valid until the next process(). It may be built on
  // request (the particle filter's best particle's map): call it when mapRevision() changed, not
  // per scan.
  virtual const OccupancyGrid& map() const = 0;
  // Changes whenever map() would give another map (a map update, a rewritten history); 0 before
  // anything was mapped.
  virtual uint64_t mapRevision() const = 0;

  // The counters, in the order of the RESULT line.
  virtual MapperCounters counters() const = 0;

  // Pose hypotheses besides the estimate, e.g. the particle filter's particles at the latest
  // scan (map frame), into `poses`; returns the index of the one that map() and trajectory()
  // follow, or -1 (and no poses) for a mapper that keeps one hypothesis.
  virtual int hypotheses(std::vector<Pose2D>* poses) const {
    poses->clear();
    return -1;
  }
};

}  // namespace lidarmap::slam
