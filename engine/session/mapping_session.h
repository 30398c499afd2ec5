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
#include "costmap/costmap_params.h"
#include "costmap/layered_costmap.h"
#include "detect/object_detector.h"
#include "detect/object_tracker.h"
#include "geometry/pose2d.h"
#include "io/map_file.h"
#include "io/recording.h"
#include "session/scan_filter_stage.h"
#include "session/point_cloud_builder.h"
#include "session/scan_source.h"
#include "session/snapshot.h"
#include "slam/hector_mapper.h"
#include "slam/hector_options.h"
#include "slam/occupancy_grid.h"
#include "slam/particle_filter_mapper.h"
#include "slam/rbpf_odometry.h"
#include "slam/rbpf_options.h"
#include "slam/scan_matcher_odometry.h"

namespace lidarmap::session {

class RecordingPlayer;
class SensorControl;

// Unknown cells kept around the known part of a saved map.
inline constexpr int kSavedMapMargin = 5;

// Which mapper a session runs.
enum class MapperKind { kHector, kRbpf };

struct SessionOptions {
  std::chrono::milliseconds rate_window{1000};  // scans per second are counted over this window
  bool mapping = true;                          // run the mapper on every scan
  slam::HectorOptions hector;  // the mapper's options (use_odometry: a recording's odometry)
  // kRbpf: the particle filter (options `rbpf`) on the recording's wheel odometry when the first
  // scan has some, else on laser odometry (options `laser_odometry`). The snapshot then has the
  // best particle's map and trajectory and every particle's pose.
  MapperKind mapper = MapperKind::kHector;
  slam::RbpfOptions rbpf;
  slam::ScanMatcherOdometryOptions laser_odometry;
  // Software range gate and mean filter before the mapper (both off by default).
  ScanFilterOptions scan_filter;
  // The snapshot's map image and trajectory are rebuilt at most this often (wall time), since
  // building them copies the grid. The interval stretches to 5x the time the last image took to
  // build, so that a huge map never takes more than a sixth of the mapping thread.
  std::chrono::milliseconds publish_interval{200};

  // A layered costmap in the map frame (needs `mapping`): the static layer takes the live map
  // whenever the map image is rebuilt, the obstacle layer every scan at the mapper's pose, then
  // inflation. updateMap runs at most every costmap_interval (5 Hz: what a planner needs, and
  // the full reinflation after each new static map stays a small part of the mapping thread).
  bool costmap = true;
  costmap::CostmapParams costmap_params = costmap::labRobotCostmapParams();
  // A map (e.g. a loaded map_server map) that the static layer keeps instead of the live map;
  // null: the static layer follows the live map.
  std::shared_ptr<const io::OccupancyMap> static_map;
  std::chrono::milliseconds costmap_interval{200};
  // Object detection and tracking on every scan (detect/); tracks go to the map frame with the
  // mapper's pose, so it needs `mapping`.
  bool detect_objects = true;
  detect::ObjectDetectorOptions detector;
  detect::ObjectTrackerOptions tracker;
  // The registered scans as a 3D point cloud (Snapshot::cloud; needs `mapping`).
  bool point_cloud = true;
  PointCloudOptions cloud;
};

// What a restart of mapping sets: the mapper and the options of both mappers. The particle
// filter's cells (gmapping's delta) follow hector.map_resolution, so that one map_resolution
// serves both; `rbpf.delta` is ignored.
struct MapperSettings {
  MapperKind mapper = MapperKind::kHector;
  slam::HectorOptions hector;
  slam::RbpfOptions rbpf;
};
// The settings as a session would run them (rbpf.delta = hector.map_resolution).
MapperSettings normalized(MapperSettings settings);
// Checks both mappers' options (slam::validate); the message names the mapper and the option.
Status validate(const MapperSettings& settings);

// A pose of the trajectory with the stamp of the scan it belongs to (s, the scan's clock).
struct StampedPose {
  double stamp = 0.0;
  Pose2D pose;
};

// The pipeline, one scan at a time: pulls scans from a ScanSource, maps them with a
// slam::HectorMapper and publishes what it has made of them as an immutable Snapshot (the latest
// scan, the map image, the pose and trajectory, statistics, the costmap layers, the footprint and
// the tracked objects). When the source is a RecordingPlayer, the recorded odometry goes to the
// mapper with each scan (used when options.hector.use_odometry). Deterministic: the same scans and
// options give the same map and trajectory, whatever the timing.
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
  // Switches the mapper (the particle filter or Hector, with the session's options for it) and
  // starts mapping afresh as resetMap() does. Nothing happens when it is the one running.
  void setMapper(MapperKind kind);
  MapperKind mapperKind() const { return mapper_kind_; }
  // Restarts mapping (as resetMap) with another mapper and/or new options for both, e.g. another
  // map_resolution or number of particles. Fails, changing nothing, for settings validate()
  // rejects or when mapping is off.
  Status restartMapping(const MapperSettings& settings);
  // The same with new Hector options (and map_resolution), keeping the mapper and the rest.
  Status restartMapping(const slam::HectorOptions& hector);
  // The settings in force.
  MapperSettings mapperSettings() const;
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
  Result<io::OccupancyMap> currentMap() const;
  // Every scan's pose so far, oldest first.
  const std::vector<StampedPose>& trajectory() const { return trajectory_; }
  // The mapper (nullptr when mapping is off or the particle filter runs).
  const slam::HectorMapper* mapper() const { return mapper_.get(); }
  // The particle filter (nullptr unless options().mapper is kRbpf and mapping is on).
  const slam::ParticleFilterMapper* particleFilter() const { return pf_.get(); }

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
  const std::shared_ptr<const io::OccupancyMap>& staticMap() const { return static_map_; }
  // The costmap (nullptr when off).
  const costmap::LayeredCostmap* costmap() const { return costmap_.get(); }
  // The point cloud so far (nullptr when off).
  const PointCloudBuilder* pointCloud() const { return cloud_builder_.get(); }
  // The tracker (nullptr when detection is off).
  const detect::ObjectTracker* tracker() const { return tracker_.get(); }

 private:
  using Clock = std::chrono::steady_clock;
  double currentRate(Clock::time_point now);
  void publish(std::shared_ptr<Snapshot> next);
  // Unpublished map or trajectory changes whose interval has passed.
  bool mappingDue(Clock::time_point now) const;
  // Renews the map image and trajectory of `next` when they are due (or `force`d and changed).
  void refreshMapping(Snapshot& next, Clock::time_point now, bool force);
  ReplayStatus replayStatus() const;
  void makeMapper();
  bool hasMapper() const { return mapper_ || pf_; }
  uint64_t mapUpdates() const;
  // The mapper's (finest) grid; for the particle filter the best particle's, rebuilt when changed.
  const slam::OccupancyGrid& grid() const;
  // Runs the particle filter on one scan; returns its pose.
  Pose2D processRbpf(const LaserScan& scan, const std::optional<Pose2D>& odometry);
  void makeCostmap();
  // Scan work besides the mapper: obstacle layer, detection and tracking, D_min.
  void perceive(const LaserScan& scan, const Pose2D& pose, Snapshot& next);
  bool costmapDue(Clock::time_point now) const;
  // Runs updateMap and renews the snapshot's costmap images when due (or `force`d).
  void refreshCostmap(Snapshot& next, Clock::time_point now, bool force);

  SessionOptions options_;  // hector, scan_filter and costmap_params.costmap change at run time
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
  ScanFilterStage scan_filter_;
  uint64_t mapped_scans_ = 0;  // scans handed to a mapper in this session

  // Mapping state (worker thread).
  MapperKind mapper_kind_;
  std::unique_ptr<slam::HectorMapper> mapper_;
  std::unique_ptr<slam::ParticleFilterMapper> pf_;
  std::unique_ptr<slam::RbpfOdometry> pf_odometry_;  // the filter's odometry
  mutable std::unique_ptr<slam::OccupancyGrid> pf_grid_;  // the best particle's map, as of
  mutable uint64_t pf_grid_updates_ = 0;                  // this many filter updates
  std::vector<StampedPose> trajectory_;
  uint64_t map_revision_ = 0;        // revisions of the map image handed out
  uint64_t imaged_map_updates_ = 0;  // the mapper's map_updates when the image was built
  std::size_t published_poses_ = 0;  // trajectory_.size() when the snapshot's was built
  Clock::time_point last_map_image_{};
  Clock::time_point last_trajectory_{};
  Clock::duration map_interval_{};  // publish_interval, stretched by slow image builds

  // Costmap and detection state (worker thread).
  costmap::InflationOptions inflation_;  // in force (setInflation changes it)
  // The pinned static map (setStaticMap); null: the static layer follows the live map.
  std::shared_ptr<const io::OccupancyMap> static_map_;
  std::unique_ptr<costmap::LayeredCostmap> costmap_;
  costmap::ObstacleLayer* obstacle_layer_ = nullptr;  // owned by costmap_; null when absent
  costmap::StaticLayer* static_layer_ = nullptr;
  costmap::InflationLayer* inflation_layer_ = nullptr;
  bool static_map_pending_ = false;     // the map image was rebuilt: refresh the static layer
  bool costmap_dirty_ = false;          // scans or options wait for the next updateMap
  bool costmap_force_ = false;          // setInflation: update at the next step, whatever the time
  uint64_t costmap_revision_ = 0;       // CostmapImages handed out
  uint64_t layer_revision_ = 0;         // CostImages handed out
  uint64_t imaged_static_version_ = 0;  // static_revision_ when its image was made
  uint64_t static_revision_ = 0;        // maps given to the static layer
  Clock::time_point last_costmap_{};
  std::unique_ptr<detect::ObjectDetector> detector_;
  std::unique_ptr<detect::ObjectTracker> tracker_;
  std::unique_ptr<PointCloudBuilder> cloud_builder_;

  mutable std::mutex snapshot_mutex_;  // guards snapshot_ (the pointer, not the value)
  std::shared_ptr<const Snapshot> snapshot_;
};

}  // namespace lidarmap::session
