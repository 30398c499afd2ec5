#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "common/result.h"
#include "costmap/layered_costmap.h"
#include "detect/object_tracker.h"
#include "geometry/pose2d.h"
#include "io/map_file.h"
#include "io/recording.h"
#include "session/mapper_settings.h"
#include "session/mapping_pipeline.h"
#include "session/point_cloud_builder.h"
#include "session/scan_filter_stage.h"
#include "session/scan_source.h"
#include "session/snapshot.h"
#include "slam/mapper.h"

namespace lidarmap::session {

class RecordingPlayer;
class SensorControl;

// What a session runs: the pipeline's options (the mapper and its options, the filters, the
// costmap, detection, the point cloud) and how it counts its source's rate.
struct SessionOptions : PipelineOptions {
  std::chrono::milliseconds rate_window{1000};  // scans per second are counted over this window
};

// A source and the mapping pipeline, one scan at a time: pulls scans from a ScanSource, runs
// them through a MappingPipeline (filters, the mapper, costmap, detection) and publishes what it
// has made of them as an immutable Snapshot (the latest scan, the map image, the pose and
// trajectory, statistics, the costmap layers, the footprint and the tracked objects). When the
// source is a RecordingPlayer, the recorded odometry goes to the mapper with each scan.
// Deterministic: the same scans and options give the same map and trajectory, whatever the
// timing.
//
// Threads: start(), stop(), step(), resetMap(), setInflation(), currentMap(), trajectory() and
// recordingPlayer() belong to one thread (the mapping worker); snapshot() may be called from any
// thread and never waits for a step.
class MappingSession {
 public:
  explicit MappingSession(std::unique_ptr<ScanSource> source, SessionOptions options = {});
  ~MappingSession();  // stops the source
  MappingSession(const MappingSession&) = delete;
  MappingSession& operator=(const MappingSession&) = delete;

  Status start();
  // Stops the source; the map and trajectory stay (the final snapshot has them).
  void stop();
  // Waits up to `timeout` for one scan and processes it. Returns true when a scan was processed.
  // The snapshot is renewed when a scan arrived or the source's status changed.
  bool step(std::chrono::milliseconds timeout);
  // The latest snapshot (never null; version 0 before anything happened).
  std::shared_ptr<const Snapshot> snapshot() const;
  // The source reported that no more scans will come.
  bool finished() const { return finished_; }
  bool running() const { return running_; }
  const ScanSource& source() const { return *source_; }
  // The source as a recording player, or nullptr when it is another kind of source. Its
  // controls (speed, pause, seek) may then be used from any thread.
  RecordingPlayer* recordingPlayer() const { return player_; }
  // The source as a configurable LMS100 (live or emulated), or nullptr. Any thread.
  SensorControl* sensorControl() const { return sensor_; }
  const SessionOptions& options() const { return options_; }
  // Called by step() with every scan the source delivers, before it is mapped (e.g. to record
  // the stream): with the raw telegram and host receive time from an LMS100 source, with the
  // whole record from a recording. On the session's thread, so it must not block. Empty: none.
  void setScanTap(std::function<void(const io::RecordedScan&)> tap) { tap_ = std::move(tap); }

  // Forgets the map and the trajectory and starts mapping afresh from the next scan (whose pose
  // becomes the new origin). The source goes on.
  void resetMap();
  // Restarts mapping (as resetMap) with another mapper and/or new options, e.g. another
  // map_resolution or number of particles. Fails, changing nothing, for settings validate()
  // rejects or when mapping is off.
  Status restartMapping(const MapperSettings& settings);
  // The settings in force (normalized: every registered mapper's options).
  const MapperSettings& mapperSettings() const { return pipeline_.mapperSettings(); }
  // New software filter options, in force from the next scan (the mean filter's window starts
  // empty; no restart). Fails, changing nothing, for invalid options.
  Status setScanFilter(const ScanFilterOptions& options);
  // A new robot footprint for the costmap (CostmapOptions' footprint, robot_radius,
  // footprint_padding): the inflation reflows at the next costmap update, no restart. Fails,
  // changing nothing, for invalid values or without a costmap. Stays in force after resetMap().
  Status setFootprint(const costmap::CostmapOptions& footprint);

  // The map so far for saving: the known cells of the finest grid plus a margin of 5 cells.
  // Fails when mapping is off or nothing has been mapped yet. Copies the grid: call it on
  // request, not per scan.
  Result<io::OccupancyMap> currentMap() const { return pipeline_.currentMap(); }
  // Every mapped scan's stamp and the mapper's current pose for it, oldest first (copies).
  std::vector<StampedPose> trajectory() const { return pipeline_.trajectory(); }
  // The mapper (nullptr when mapping is off or its options are invalid).
  const slam::Mapper* mapper() const { return pipeline_.mapper(); }
  const MappingPipeline& pipeline() const { return pipeline_; }

  // New inflation_radius (m) and cost_scaling_factor (1/m) for the inflation layer, applied at
  // the next costmap update (which is then due at once; no restart, the layers keep their
  // contents). Fails, changing nothing, for values the inflation layer rejects or without a
  // costmap. Stays in force after resetMap().
  Status setInflation(double inflation_radius, double cost_scaling_factor);
  // Pins the static layer to `map` (the costmap takes its geometry; the live map no longer
  // feeds it), or with nullptr lets it follow the live map again. Applied at the next costmap
  // update. Fails, changing nothing, for a map the static layer rejects or without a costmap.
  // Stays in force after resetMap().
  Status setStaticMap(std::shared_ptr<const io::OccupancyMap> map);
  const std::shared_ptr<const io::OccupancyMap>& staticMap() const { return pipeline_.staticMap(); }
  // New map edits (null: none; MappingPipeline::setEdits), published at once with the edited
  // map, path and costmap. Stay in force after resetMap() and restartMapping().
  void setEdits(std::shared_ptr<const edit::MapEdits> edits);
  // The costmap (nullptr when off).
  const costmap::LayeredCostmap* costmap() const { return pipeline_.costmap(); }
  // The point cloud so far (nullptr when off).
  const PointCloudBuilder* pointCloud() const { return pipeline_.pointCloud(); }
  // The tracker (nullptr when detection is off).
  const detect::ObjectTracker* tracker() const { return pipeline_.tracker(); }

 private:
  using Clock = std::chrono::steady_clock;
  double currentRate(Clock::time_point now);
  void publish(std::shared_ptr<Snapshot> next);
  ReplayStatus replayStatus() const;

  SessionOptions options_;  // the pipeline's parts as it started (pipeline_ has them in force)
  std::unique_ptr<ScanSource> source_;
  RecordingPlayer* player_ = nullptr;  // source_ when it is a recording player
  SensorControl* sensor_ = nullptr;    // source_ when it is a configurable LMS100
  std::function<void(const io::RecordedScan&)> tap_;
  bool running_ = false;
  bool finished_ = false;
  uint64_t total_scans_ = 0;
  std::deque<Clock::time_point> recent_;  // arrival times within the rate window
  std::deque<std::shared_ptr<const LaserScan>> recent_scans_;  // the snapshot's recent_scans
  Clock::time_point started_at_{};
  MappingPipeline pipeline_;  // worker thread

  mutable std::mutex snapshot_mutex_;  // guards snapshot_ (the pointer, not the value)
  std::shared_ptr<const Snapshot> snapshot_;
};

}  // namespace lidarmap::session
