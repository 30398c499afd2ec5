#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/result.h"
#include "costmap/costmap_params.h"
#include "costmap/layered_costmap.h"
#include "detect/object_detector.h"
#include "detect/object_tracker.h"
#include "edit/apply_edits.h"
#include "edit/map_edits.h"
#include "geometry/pose2d.h"
#include "io/map_file.h"
#include "scan/laser_scan.h"
#include "session/mapper_settings.h"
#include "session/point_cloud_builder.h"
#include "session/scan_filter_stage.h"
#include "session/snapshot.h"
#include "slam/mapper.h"

namespace lidarmap::costmap {
class InflationLayer;
class ObstacleLayer;
class StaticLayer;
}  // namespace lidarmap::costmap

namespace lidarmap::session {

// Unknown cells kept around the known part of a saved map.
inline constexpr int kSavedMapMargin = 5;

// What the pipeline runs on the scans: the mapper and its options, the software filters before
// it, and what is made of its poses.
struct PipelineOptions {
  bool mapping = true;  // run the mapper on every scan
  // The mapper that runs (by registry name) and the options of every mapper. The recording's
  // odometry goes to the mapper with each scan; what it makes of it is its own business.
  MapperSettings mappers = defaultMapperSettings();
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
  // Map edits (edit/map_edits.h) applied to the live map whenever its image is rebuilt: the
  // snapshot shows the edited map (and keeps the raw one), the static layer takes the edited map
  // with the keepout zones occupied, and everything in the map frame (poses, footprint, objects,
  // the obstacle layer) moves into the edited frame. Null or empty: none.
  std::shared_ptr<const edit::MapEdits> edits;
  // Object detection and tracking on every scan (detect/); tracks go to the map frame with the
  // mapper's pose, so it needs `mapping`.
  bool detect_objects = true;
  detect::ObjectDetectorOptions detector;
  detect::ObjectTrackerOptions tracker;
  // The registered scans as a 3D point cloud (Snapshot::cloud; needs `mapping`).
  bool point_cloud = true;
  PointCloudOptions cloud;
};

// A pose of the trajectory with the stamp of the scan it belongs to (s, the scan's clock).
struct StampedPose {
  double stamp = 0.0;
  Pose2D pose;
};

// The one way scans become a map, for the window (MappingSession), `lidarmap-cli map` and
// Compare alike: each scan goes through the software filters (ScanFilterStage) to the mapper
// (made by name from MapperSettings through slam::MapperRegistry), and the mapper's pose to the
// point cloud, the costmap's obstacle layer and object detection; on request it writes what it
// has into a Snapshot: the map image and the trajectory, which follow the mapper's current
// trajectory (one it rewrote shows rewritten, and the image is rebuilt from the mapper's map),
// its counters and hypotheses, and the costmap layers. Deterministic: the same scans and options
// give the same map and trajectory, whatever the timing of publishInto().
//
// Not thread-safe: one thread (the session's, the CLI's, one of Compare's) drives it.
class MappingPipeline {
 public:
  using Clock = std::chrono::steady_clock;

  explicit MappingPipeline(PipelineOptions options = {});
  ~MappingPipeline();
  MappingPipeline(const MappingPipeline&) = delete;
  MappingPipeline& operator=(const MappingPipeline&) = delete;

  // Checks the options of every stage that is on; the message names the stage and the option.
  Status validate() const;
  const PipelineOptions& options() const { return options_; }
  // Whether it maps: `mapping` is on and the mapper could be made (its options are valid).
  bool mapping() const { return static_cast<bool>(mapper_); }

  // One scan from the source with the recording's odometry pose at it (nullopt: none): the
  // filters, the mapper, then the point cloud, the obstacle layer and detection at the mapper's
  // pose. Returns the scan as the mapper got it; null when the filters held it back (the
  // device-mode mean filter between two averages) or when it does not map.
  std::shared_ptr<const LaserScan> process(const LaserScan& scan,
                                           const std::optional<Pose2D>& odometry);

  // Writes the mapping parts of `next`: the pose, the mapper's counters and hypotheses, the
  // footprint, the objects and D_min of the latest scan; the map image, the trajectory (and the
  // cloud with it) when their interval has passed since the last ones, and the costmap when its
  // has; everything that changed when `force`d.
  void publishInto(Snapshot& next, Clock::time_point now, bool force);
  // Whether the map, the trajectory or the costmap has changes whose interval has passed.
  bool due(Clock::time_point now) const;

  // Forgets the map, the trajectory, the cloud, the costmap's contents and the tracks: a new
  // mapper with the same options maps from the next scan (whose pose becomes the new origin).
  // `next` loses the mapping parts. Filters, inflation, footprint and a pinned static map stay.
  void reset(Snapshot& next);
  // As reset(), with another mapper and/or new options. Fails, changing nothing, for settings
  // validate() rejects or when mapping is off.
  Status restart(const MapperSettings& settings, Snapshot& next);
  // The settings in force (normalized).
  const MapperSettings& mapperSettings() const { return options_.mappers; }
  // New software filter options, in force from the next scan (the mean filter's window starts
  // empty; no restart). Fails, changing nothing, for invalid options.
  Status setScanFilter(const ScanFilterOptions& options);
  const ScanFilterStats& scanFilterStats() const { return scan_filter_.stats(); }
  // A new robot footprint for the costmap (CostmapOptions' footprint, robot_radius,
  // footprint_padding): the inflation reflows at the next costmap update, no restart. Fails,
  // changing nothing, for invalid values or without a costmap. Stays in force after reset().
  Status setFootprint(const costmap::CostmapOptions& footprint);
  // New inflation_radius (m) and cost_scaling_factor (1/m), applied at the next costmap update
  // (which is then due at once). Fails, changing nothing, for values the inflation layer
  // rejects or without a costmap. Stays in force after reset().
  Status setInflation(double inflation_radius, double cost_scaling_factor);
  // Pins the static layer to `map`, or with nullptr lets it follow the live map again. Fails,
  // changing nothing, for a map the static layer rejects or without a costmap. Stays in force
  // after reset().
  Status setStaticMap(std::shared_ptr<const io::OccupancyMap> map);
  const std::shared_ptr<const io::OccupancyMap>& staticMap() const { return static_map_; }
  // New map edits (null: none), applied at the next publishInto (which is then due at once) and
  // again to every map after a reset or restart. When the frame they make changes, the costmap
  // starts again in the new frame.
  void setEdits(std::shared_ptr<const edit::MapEdits> edits);
  const std::shared_ptr<const edit::MapEdits>& edits() const { return options_.edits; }
  // The latest edited map (null without edits or before a map).
  const std::shared_ptr<const edit::EditedMap>& editedMap() const { return edited_; }

  // The mapper (null when it does not map).
  const slam::Mapper* mapper() const { return mapper_.get(); }
  // Scans handed to a mapper since the pipeline was made (resets and restarts included).
  uint64_t mappedScans() const { return mapped_scans_; }
  // Every mapped scan's stamp with the mapper's current pose for it, oldest first. Copies: call
  // it on request, not per scan.
  std::vector<StampedPose> trajectory() const;
  // The pose the mapper gave the latest scan (nullopt before one).
  const std::optional<Pose2D>& lastPose() const { return last_pose_; }
  // The map so far for saving: with edits, the edited map as it is (so that masks made from its
  // zones line up with it); else the known cells of the mapper's finest grid plus a margin of
  // kSavedMapMargin cells. Fails when it does not map or nothing has been mapped yet. Copies the
  // grid: call it on request, not per scan.
  Result<io::OccupancyMap> currentMap() const;

  // The costmap (null when off).
  const costmap::LayeredCostmap* costmap() const { return costmap_.get(); }
  // The point cloud so far (null when off).
  const PointCloudBuilder* pointCloud() const { return cloud_builder_.get(); }
  // The tracker (null when detection is off).
  const detect::ObjectTracker* tracker() const { return tracker_.get(); }

 private:
  void makeMapper();
  void makeCostmap();
  // Scan work besides the mapper: obstacle layer, detection and tracking, D_min.
  void perceive(const LaserScan& scan, const Pose2D& pose);
  // Renews the map image and trajectory of `next` when they are due (or `force`d and changed).
  void refreshMapping(Snapshot& next, Clock::time_point now, bool force);
  bool costmapDue(Clock::time_point now) const;
  // Runs updateMap and renews the snapshot's costmap images when due (or `force`d).
  void refreshCostmap(Snapshot& next, Clock::time_point now, bool force);

  PipelineOptions options_;  // mappers, scan_filter and costmap_params change at run time
  ScanFilterStage scan_filter_;
  uint64_t mapped_scans_ = 0;

  // Mapping.
  std::unique_ptr<slam::Mapper> mapper_;
  std::vector<double> stamps_;       // every mapped scan's stamp
  std::optional<Pose2D> last_pose_;  // what the mapper returned for the latest scan
  uint64_t map_revision_ = 0;        // revisions of the map image handed out
  uint64_t imaged_revision_ = 0;     // the mapper's mapRevision() when the image was built
  std::size_t published_poses_ = 0;  // the mapper's scans() when the snapshot's path was built
  Clock::time_point last_map_image_{};
  Clock::time_point last_trajectory_{};
  Clock::duration map_interval_{};  // publish_interval, stretched by slow image builds
  // The latest map image (the static layer follows it).
  std::shared_ptr<const MapImage> map_image_;
  // Edits.
  void applyEdits(Snapshot& next);  // edited_ from map_image_ and options_.edits
  std::shared_ptr<const edit::EditedMap> edited_;
  std::shared_ptr<const MapImage> edited_image_;
  Pose2D frame_;               // raw map frame -> edited frame (edited_->frame, or identity)
  bool edits_pending_ = false;  // setEdits: apply at the next publishInto

  // Costmap and detection.
  costmap::InflationOptions inflation_;                 // in force (setInflation changes it)
  std::shared_ptr<const io::OccupancyMap> static_map_;  // pinned; null: the live map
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
  // What the latest scan's perception made (the snapshot takes them as they are).
  std::shared_ptr<const std::vector<costmap::Point2D>> footprint_;
  std::shared_ptr<const std::vector<SeenObject>> objects_;
  double angle_increment_ = 0.0;
  bool perceived_ = false;  // a scan was perceived since the last reset
};

}  // namespace lidarmap::session
