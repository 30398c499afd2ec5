#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "costmap/point2d.h"
#include "edit/apply_edits.h"
#include "geometry/point_cloud.h"
#include "geometry/pose2d.h"
#include "scan/laser_scan.h"
#include "session/cost_image.h"
#include "session/map_image.h"
#include "session/scan_filter_stage.h"
#include "session/scan_source.h"
#include "session/seen_object.h"
#include "slam/mapper.h"

namespace lidarmap::session {

// The shared empty trajectory (so that default snapshots do not allocate one each).
inline std::shared_ptr<const std::vector<Pose2D>> emptyTrajectory() {
  static const auto empty = std::make_shared<const std::vector<Pose2D>>();
  return empty;
}

// How many of the latest scans a snapshot carries (Snapshot::recent_scans): 2.56 s at 50 Hz.
inline constexpr std::size_t kRecentScans = 128;

using ScanList = std::vector<std::shared_ptr<const LaserScan>>;

// The shared empty scan list.
inline std::shared_ptr<const ScanList> emptyScanList() {
  static const auto empty = std::make_shared<const ScanList>();
  return empty;
}

// Where a recording being replayed is (seconds from its first scan).
struct ReplayStatus {
  bool active = false;    // the source is a recording player
  double position = 0;    // s, stamp of the next scan to play
  double duration = 0;    // s
  double speed = 1.0;     // 1 = real time; 0 = as fast as possible
  std::size_t index = 0;  // next scan
  std::size_t size = 0;   // scans in the recording
  bool paused = false;
};

// What the mapping session has produced so far, as one immutable value. Snapshots cross threads
// as std::shared_ptr<const Snapshot>; a viewer compares `version` (and the identity of the shared
// parts) to skip what has not changed. Heavy parts are shared pointers so that consecutive
// snapshots share them without copying.
struct Snapshot {
  uint64_t version = 0;  // increases by one whenever anything below changes; 0 = nothing yet

  // The latest scan in the robot frame; nullptr before the first one. The pointer changes only
  // when a new scan arrived, so `scan.get()` identifies it.
  std::shared_ptr<const LaserScan> scan;
  uint64_t scan_index = 0;  // 1-based number of `scan` in this session (0: none)
  // When the session got `scan` from its source (steady_clock: CLOCK_MONOTONIC on Linux, as
  // QElapsedTimer), for the latency from arrival to screen.
  std::chrono::steady_clock::time_point scan_arrival{};
  // The scan as the mapper got it, after the software range gate and mean filter
  // (SessionOptions::scan_filter); `scan` itself stays as the source delivered it. Without
  // filters the same pointer as `scan`; the last one passed on while the device-mode mean filter
  // collects its window; null when mapping is off or before the first.
  std::shared_ptr<const LaserScan> mapped_scan;
  // The latest scans, oldest first, at most kRecentScans, the last one being `scan`: element k
  // of n is scan number scan_index - (n - 1 - k). A viewer that sees only some snapshots (the
  // GUI gets at most 30 a second) still gets every scan, unless it misses more than
  // kRecentScans in a row, which it can tell from scan_index. Never null.
  std::shared_ptr<const ScanList> recent_scans = emptyScanList();

  SourceStatus source_status;  // as the source reported it at the last step
  std::string source;          // the source's description, e.g. "LMS100 at 192.168.0.1:2111"
  ReplayStatus replay;         // when the source is a recording

  // Session statistics.
  double scans_per_second = 0;  // scans the session processed per second, over the last second
  uint64_t dropped = 0;         // scans lost before they reached the session (source's count)
  uint64_t total_scans = 0;     // scans the session processed
  uint64_t mapped_scans = 0;    // scans handed to the mapper (after the filters)
  bool running = false;         // the session has a started source that is not finished
  // The software filters' accounting (scan_filter_stage.h).
  ScanFilterStats filter_stats;

  // Mapping (when SessionOptions::mapping). The map and the trajectory are renewed at most every
  // SessionOptions::publish_interval (the map only when the mapper changed it); the pointers
  // change only when their contents do. Map frame: x right, y up, metres; the first scan's laser
  // pose is the origin.
  bool mapping = false;
  std::shared_ptr<const MapImage> map;  // nullptr until the first map update
  // With map edits (PipelineOptions::edits, not empty): `map` is the edited map, `raw_map` the
  // mapper's map as it is, and `edits` the edited map with the edited-cells layer, the zones and
  // the frame transform (raw -> edited) that `pose`, `trajectory`, `footprint`, `objects` and
  // `costmap` are already in. Null without edits.
  std::shared_ptr<const MapImage> raw_map;
  std::shared_ptr<const edit::EditedMap> edits;
  bool has_pose = false;                // a scan has been mapped
  Pose2D pose;                          // the laser's pose at the latest scan
  // The laser's pose at every scan mapped so far, oldest first (never null).
  std::shared_ptr<const std::vector<Pose2D>> trajectory = emptyTrajectory();
  std::string mapper;  // the registry name of the mapper that runs (slam/mapper_registry.h)
  // The mapper's counters (slam::Mapper::counters()), renewed with the trajectory; null before.
  std::shared_ptr<const slam::MapperCounters> mapper_counters;
  // The mapper's pose hypotheses at the latest scan (slam::Mapper::hypotheses(): the particle
  // filter's particles, map frame) and the index of the one whose map is `map`; null / -1 for a
  // mapper with one hypothesis (Hector).
  std::shared_ptr<const std::vector<Pose2D>> particles;
  int best_particle = -1;
  // The registered scans as a 3D cloud (when SessionOptions::point_cloud), map frame; renewed
  // with the trajectory (at most every publish_interval). Copies share the cloud's full chunks.
  // Null before the first scan is mapped.
  std::shared_ptr<const PointCloud> cloud;

  // Costmap (when SessionOptions::costmap and a map exists), map frame. Renewed at most every
  // SessionOptions::costmap_interval; null before the first costmap update.
  std::shared_ptr<const CostmapImages> costmap;
  // The padded footprint polygon at `pose` (map frame, m); null without a costmap.
  std::shared_ptr<const std::vector<costmap::Point2D>> footprint;

  // Objects (when SessionOptions::detect_objects): the tracker's confirmed tracks after the
  // latest scan, map frame; null before the first scan.
  std::shared_ptr<const std::vector<SeenObject>> objects;
  // D_min at kMinDetectableRanges for the latest scan's angular step (size 0 before a scan).
  std::array<MinDetectable, kMinDetectableRanges.size()> min_detectable{};
  double angle_increment = 0.0;  // rad, of the latest scan
};

}  // namespace lidarmap::session
