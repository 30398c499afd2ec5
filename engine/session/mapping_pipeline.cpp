#include "session/mapping_pipeline.h"

#include <algorithm>
#include <utility>

#include "costmap/inflation_layer.h"
#include "costmap/obstacle_layer.h"
#include "costmap/static_layer.h"
#include "detect/min_detectable_size.h"
#include "slam/mapper_registry.h"

namespace lidarmap::session {

MappingPipeline::MappingPipeline(PipelineOptions options) : options_(std::move(options)) {
  options_.mappers = normalized(std::move(options_.mappers));
  map_interval_ = options_.publish_interval;
  scan_filter_.setOptions(options_.scan_filter);  // invalid: validate() says why
  makeMapper();
  inflation_ = options_.costmap_params.inflation_layer;
  static_map_ = options_.static_map;
  edits_pending_ = options_.edits && !options_.edits->empty();
  if (options_.mapping && options_.detect_objects &&
      detect::ObjectDetector::validate(options_.detector).ok() &&
      detect::ObjectTracker::validate(options_.tracker).ok()) {
    detector_ = std::make_unique<detect::ObjectDetector>(options_.detector);
    tracker_ = std::make_unique<detect::ObjectTracker>(options_.tracker);
  }
  if (options_.mapping && options_.point_cloud && session::validate(options_.cloud).ok())
    cloud_builder_ = std::make_unique<PointCloudBuilder>(options_.cloud);
  if (options_.mapping && options_.costmap && costmap::validate(options_.costmap_params).ok())
    makeCostmap();
}

MappingPipeline::~MappingPipeline() = default;

Status MappingPipeline::validate() const {
  if (!options_.mapping) return Status::success();
  // The mapper that runs; the others' options are checked when one is chosen (restart()).
  if (const slam::MapperConfig* c = options_.mappers.current()) {
    if (const Status v = c->options().validate(); !v)
      return Status::failure("mapper options: " + v.error());
  } else {
    return Status::failure("mapper options: unknown mapper '" + options_.mappers.mapper + "'");
  }
  if (!mapper_) return Status::failure("mapper options: the mapper could not be made");
  if (const Status v = session::validate(options_.scan_filter); !v) return v;
  if (options_.costmap) {
    if (const Status v = costmap::validate(options_.costmap_params); !v)
      return Status::failure("costmap options: " + v.error());
  }
  if (options_.detect_objects) {
    if (const Status v = detect::ObjectDetector::validate(options_.detector); !v)
      return Status::failure("detector options: " + v.error());
    if (const Status t = detect::ObjectTracker::validate(options_.tracker); !t)
      return Status::failure("tracker options: " + t.error());
  }
  if (options_.point_cloud) {
    if (const Status v = session::validate(options_.cloud); !v)
      return Status::failure("point cloud options: " + v.error());
  }
  return Status::success();
}

void MappingPipeline::makeMapper() {
  mapper_.reset();
  stamps_.clear();
  stamps_.shrink_to_fit();
  last_pose_.reset();
  if (!options_.mapping) return;
  const slam::MapperConfig* config = options_.mappers.current();
  if (!config) return;
  Result<std::unique_ptr<slam::Mapper>> made = slam::MapperRegistry::global().make(*config);
  if (made) mapper_ = std::move(made).value();
}

std::shared_ptr<const LaserScan> MappingPipeline::process(const LaserScan& scan,
                                                          const std::optional<Pose2D>& odometry) {
  if (!mapper_) return nullptr;
  std::optional<LaserScan> filtered = scan_filter_.process(scan);
  if (!filtered) return nullptr;
  auto mapped = std::make_shared<const LaserScan>(std::move(*filtered));
  const Pose2D pose = mapper_->process(*mapped, odometry);
  stamps_.push_back(mapped->stamp);
  last_pose_ = pose;
  ++mapped_scans_;
  if (cloud_builder_) cloud_builder_->add(*mapped, pose);
  perceive(*mapped, pose);
  return mapped;
}

std::vector<StampedPose> MappingPipeline::trajectory() const {
  std::vector<StampedPose> out;
  if (!mapper_) return out;
  const std::vector<Pose2D> poses = mapper_->trajectory();
  const std::size_t n = std::min(poses.size(), stamps_.size());
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back({stamps_[i], poses[i]});
  return out;
}

void MappingPipeline::publishInto(Snapshot& next, Clock::time_point now, bool force) {
  if (!mapper_) return;
  next.mapper = options_.mappers.mapper;
  next.has_pose = last_pose_.has_value();
  if (last_pose_) next.pose = frame_.compose(*last_pose_);
  std::vector<Pose2D> hypotheses;
  const int best = mapper_->hypotheses(&hypotheses);
  if (best >= 0) {
    next.particles = std::make_shared<const std::vector<Pose2D>>(std::move(hypotheses));
    next.best_particle = best;
  } else {
    next.particles = nullptr;
    next.best_particle = -1;
  }
  if (perceived_) {
    if (footprint_) next.footprint = footprint_;
    if (objects_) next.objects = objects_;
    next.angle_increment = angle_increment_;
    for (std::size_t k = 0; k < kMinDetectableRanges.size(); ++k) {
      next.min_detectable[k].range = kMinDetectableRanges[k];
      next.min_detectable[k].size =
          detect::minDetectableSizeAtRange(kMinDetectableRanges[k], angle_increment_);
    }
  }
  refreshMapping(next, now, force || edits_pending_);
  refreshCostmap(next, now, force);
}

bool MappingPipeline::due(Clock::time_point now) const {
  if (!mapper_) return false;
  const bool map_due =
      mapper_->mapRevision() != imaged_revision_ && now - last_map_image_ >= map_interval_;
  const bool path_due =
      mapper_->scans() != published_poses_ && now - last_trajectory_ >= options_.publish_interval;
  return map_due || path_due || edits_pending_ || costmapDue(now);
}

void MappingPipeline::refreshMapping(Snapshot& next, Clock::time_point now, bool force) {
  const uint64_t revision = mapper_->mapRevision();
  bool map_rebuilt = false;
  if (revision != imaged_revision_ &&
      (force || imaged_revision_ == 0 || now - last_map_image_ >= map_interval_)) {
    const Clock::time_point t0 = Clock::now();
    // The whole image from the mapper's map as it is now: after a rewritten history the mapper
    // rebuilt its map, and so is the image.
    map_image_ =
        std::make_shared<const MapImage>(MapImage::fromGrid(mapper_->map(), ++map_revision_));
    next.map = map_image_;
    const Clock::duration took = Clock::now() - t0;
    // A zero interval means "every change" (tests, offline runs): no adaptive stretch, which would
    // make what is published depend on the machine's load.
    map_interval_ = options_.publish_interval == Clock::duration::zero()
                        ? Clock::duration::zero()
                        : std::max<Clock::duration>(options_.publish_interval, 5 * took);
    imaged_revision_ = revision;
    last_map_image_ = now;
    map_rebuilt = true;
    if (!static_map_) static_map_pending_ = true;  // the static layer follows the same throttle
  }
  const bool edits_changed = edits_pending_;
  if ((map_rebuilt || edits_pending_) && map_image_) applyEdits(next);
  const std::size_t scans = mapper_->scans();
  if ((scans != published_poses_ || edits_changed) &&
      (force || map_rebuilt || published_poses_ == 0 ||
       now - last_trajectory_ >= options_.publish_interval)) {
    // The mapper's trajectory as it is now, not the poses it returned scan by scan: the particle
    // filter's best history, corrected by later updates, or a pose graph's after a loop closure.
    std::vector<Pose2D> path = mapper_->trajectory();
    if (edited_)
      for (Pose2D& p : path) p = frame_.compose(p);
    next.trajectory = std::make_shared<const std::vector<Pose2D>>(std::move(path));
    next.mapper_counters = std::make_shared<const slam::MapperCounters>(mapper_->counters());
    published_poses_ = scans;
    last_trajectory_ = now;
    // The cloud grows with the trajectory, so it follows the same throttle.
    if (cloud_builder_) next.cloud = std::make_shared<const PointCloud>(cloud_builder_->cloud());
  }
}

void MappingPipeline::applyEdits(Snapshot& next) {
  edits_pending_ = false;
  const Pose2D old_frame = frame_;
  if (!options_.edits || options_.edits->empty()) {
    edited_.reset();
    edited_image_.reset();
    frame_ = Pose2D{};
    next.map = map_image_;
    next.raw_map = nullptr;
    next.edits = nullptr;
  } else {
    auto e = edit::applyEdits(toOccupancyMap(*map_image_), *options_.edits);
    if (!e) return;  // the live map is never empty or rotated
    edited_ = std::make_shared<const edit::EditedMap>(std::move(e).value());
    frame_ = edited_->frame;
    edited_image_ = std::make_shared<const MapImage>(
        MapImage::fromOccupancyMap(edited_->map, map_image_->revision));
    next.map = edited_image_;
    next.raw_map = map_image_;
    next.edits = edited_;
  }
  if (!static_map_) static_map_pending_ = true;
  costmap_force_ = true;
  const bool frame_changed =
      old_frame.x != frame_.x || old_frame.y != frame_.y || old_frame.theta != frame_.theta;
  if (frame_changed && costmap_) {
    // The obstacle layer's cells and the tracks are in the old frame: start them again.
    makeCostmap();
    if (!static_map_) static_map_pending_ = true;
    costmap_dirty_ = true;
    costmap_force_ = true;
    next.costmap = nullptr;
    if (tracker_) tracker_->reset();
  }
}

void MappingPipeline::setEdits(std::shared_ptr<const edit::MapEdits> edits) {
  options_.edits = std::move(edits);
  edits_pending_ = true;
  costmap_dirty_ = true;
}

void MappingPipeline::reset(Snapshot& next) {
  if (!options_.mapping) return;
  makeMapper();
  edited_.reset();
  edited_image_.reset();
  frame_ = Pose2D{};
  edits_pending_ = options_.edits && !options_.edits->empty();
  next.raw_map = nullptr;
  next.edits = nullptr;
  if (cloud_builder_) cloud_builder_->clear();
  imaged_revision_ = 0;
  published_poses_ = 0;
  map_interval_ = options_.publish_interval;
  map_image_.reset();
  footprint_.reset();
  objects_.reset();
  perceived_ = false;
  next.map = nullptr;
  next.has_pose = false;
  next.pose = Pose2D{};
  next.trajectory = emptyTrajectory();
  next.cloud = nullptr;
  next.mapper_counters = nullptr;
  next.particles = nullptr;
  next.best_particle = -1;
  next.costmap = nullptr;
  next.footprint = nullptr;
  next.objects = nullptr;
  if (costmap_) makeCostmap();
  if (tracker_) tracker_->reset();
}

Status MappingPipeline::restart(const MapperSettings& settings, Snapshot& next) {
  if (!options_.mapping) return Status::failure("mapping is off in this session");
  if (const Status s = session::validate(settings); !s)
    return Status::failure("mapper options: " + s.error());
  options_.mappers = normalized(settings);
  reset(next);
  next.mapper = options_.mappers.mapper;
  return Status::success();
}

void MappingPipeline::makeCostmap() {
  costmap::CostmapParams params = options_.costmap_params;
  params.inflation_layer = inflation_;
  costmap_ = costmap::buildLayeredCostmap(params);
  static_layer_ = dynamic_cast<costmap::StaticLayer*>(costmap_->layer("static"));
  obstacle_layer_ = dynamic_cast<costmap::ObstacleLayer*>(costmap_->layer("obstacle"));
  inflation_layer_ = dynamic_cast<costmap::InflationLayer*>(costmap_->layer("inflation"));
  static_map_pending_ = false;
  costmap_dirty_ = false;
  costmap_force_ = false;
  static_revision_ = 0;
  imaged_static_version_ = 0;
  last_costmap_ = Clock::time_point{};
  if (static_map_ && static_layer_ && static_layer_->setMap(*static_map_).ok()) {
    ++static_revision_;
    costmap_dirty_ = true;
  }
  if (tracker_) {
    // A track on a lethal cell of the static map is static: the map already holds it.
    const costmap::StaticLayer* layer = static_layer_;
    tracker_->setStaticMap([layer](double x, double y) {
      if (!layer || !layer->hasMap()) return false;
      const costmap::Costmap2D& g = *layer->grid();
      int mx = 0, my = 0;
      return g.worldToMap(x, y, mx, my) && g.getCost(mx, my) == costmap::kLethalObstacle;
    });
  }
}

Status MappingPipeline::setStaticMap(std::shared_ptr<const io::OccupancyMap> map) {
  if (!costmap_ || !static_layer_) return Status::failure("this session has no static layer");
  if (map) {
    if (Status s = static_layer_->setMap(*map); !s) return s;
    ++static_revision_;
    static_map_pending_ = false;
  } else {
    static_map_pending_ = mapping();  // the live map again, at the next update
  }
  static_map_ = std::move(map);
  costmap_dirty_ = true;
  costmap_force_ = true;
  return Status::success();
}

Status MappingPipeline::setScanFilter(const ScanFilterOptions& options) {
  if (const Status s = scan_filter_.setOptions(options); !s) return s;
  options_.scan_filter = options;
  return Status::success();
}

Status MappingPipeline::setFootprint(const costmap::CostmapOptions& footprint) {
  if (!costmap_) return Status::failure("this session has no costmap");
  costmap::CostmapOptions o = options_.costmap_params.costmap;
  o.footprint = footprint.footprint;
  o.robot_radius = footprint.robot_radius;
  o.footprint_padding = footprint.footprint_padding;
  if (const Status s = costmap::validate(o); !s) return s;
  options_.costmap_params.costmap = o;
  costmap_->setFootprint(costmap::footprintFrom(o));
  costmap_dirty_ = true;
  costmap_force_ = true;
  return Status::success();
}

Status MappingPipeline::setInflation(double inflation_radius, double cost_scaling_factor) {
  if (!inflation_layer_) return Status::failure("this session has no inflation layer");
  costmap::InflationOptions o = inflation_;
  o.inflation_radius = inflation_radius;
  o.cost_scaling_factor = cost_scaling_factor;
  if (const Status s = inflation_layer_->setOptions(o); !s) return s;
  inflation_ = o;
  costmap_dirty_ = true;
  costmap_force_ = true;
  return Status::success();
}

void MappingPipeline::perceive(const LaserScan& scan, const Pose2D& raw_pose) {
  // The laser's pose stands for the robot's: the mapper tracks the laser, and the lab robot's
  // scanner sits on its centre line. In the edited map's frame when there are edits.
  const Pose2D pose = frame_.compose(raw_pose);
  perceived_ = true;
  angle_increment_ = scan.angle_increment;
  if (obstacle_layer_) {
    obstacle_layer_->addScan(scan, pose);
    costmap_dirty_ = true;
  }
  if (costmap_) {
    footprint_ = std::make_shared<const std::vector<costmap::Point2D>>(
        costmap_->footprint().transformed(pose));
  }
  if (detector_ && tracker_) {
    tracker_->update(scan.stamp, pose, detector_->detect(scan));
    auto objects = std::make_shared<std::vector<SeenObject>>();
    for (const detect::Track& t : tracker_->tracks()) {
      if (!t.confirmed) continue;
      SeenObject o;
      o.id = t.id;
      o.x = t.position.x();
      o.y = t.position.y();
      o.diameter = t.diameter;
      o.shape = t.shape;
      o.moving = t.motion == detect::MotionState::kMoving;
      o.confirmed = t.confirmed;
      objects->push_back(o);
    }
    objects_ = std::move(objects);
  }
}

bool MappingPipeline::costmapDue(Clock::time_point now) const {
  if (!costmap_ || !costmap_dirty_ || !last_pose_) return false;
  if (static_layer_ && !static_layer_->hasMap() && !static_map_pending_) return false;
  return costmap_force_ || now - last_costmap_ >= options_.costmap_interval;
}

void MappingPipeline::refreshCostmap(Snapshot& next, Clock::time_point now, bool force) {
  if (!costmap_ || !last_pose_) return;
  if (static_map_pending_ && static_layer_ && map_image_) {
    // The live map as the viewers see it, with a map file's trinary thresholds, so that the
    // costmap of the live map equals the costmap of the map saved from it; edited, with the
    // keepout zones occupied.
    const io::OccupancyMap live =
        edited_ ? edit::withKeepoutOccupied(*edited_) : toOccupancyMap(*map_image_);
    if (static_layer_->setMap(costmap::trinaryMap(live)).ok()) ++static_revision_;
    costmap_dirty_ = true;
  }
  static_map_pending_ = false;
  // Without a static map the costmap has no geometry that matches the map yet.
  if (static_layer_ && !static_layer_->hasMap()) return;
  if (!costmap_dirty_) return;
  if (!force && !costmap_force_ && costmap_revision_ > 0 &&
      now - last_costmap_ < options_.costmap_interval)
    return;
  const Pose2D pose = frame_.compose(*last_pose_);
  const Clock::time_point t0 = Clock::now();
  costmap_->updateMap(pose.x, pose.y, pose.theta);
  const double took_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  costmap_dirty_ = false;
  costmap_force_ = false;
  last_costmap_ = now;

  auto images = std::make_shared<CostmapImages>();
  if (next.costmap) images->layers = next.costmap->layers;
  const auto image = [this](const costmap::Costmap2D* grid) -> std::shared_ptr<const CostImage> {
    if (!grid) return nullptr;
    return std::make_shared<const CostImage>(CostImage::fromCostmap(*grid, ++layer_revision_));
  };
  auto& layers = images->layers;
  if (static_layer_ && (static_revision_ != imaged_static_version_ ||
                        !layers[static_cast<std::size_t>(CostLayer::kStatic)])) {
    layers[static_cast<std::size_t>(CostLayer::kStatic)] = image(static_layer_->grid());
    imaged_static_version_ = static_revision_;
  }
  if (obstacle_layer_)
    layers[static_cast<std::size_t>(CostLayer::kObstacle)] = image(obstacle_layer_->grid());
  if (inflation_layer_)
    layers[static_cast<std::size_t>(CostLayer::kInflation)] = image(inflation_layer_->grid());
  layers[static_cast<std::size_t>(CostLayer::kMaster)] = image(&costmap_->costmap());
  images->revision = ++costmap_revision_;
  images->inflation_radius = inflation_.inflation_radius;
  images->cost_scaling_factor = inflation_.cost_scaling_factor;
  images->inscribed_radius = costmap_->inscribedRadius();
  images->update_ms = took_ms;
  next.costmap = std::move(images);
}

Result<io::OccupancyMap> MappingPipeline::currentMap() const {
  if (!mapper_) return Result<io::OccupancyMap>::failure("mapping is off in this session");
  if (mapper_->mapRevision() == 0)
    return Result<io::OccupancyMap>::failure("nothing has been mapped yet");
  if (options_.edits && !options_.edits->empty()) {
    auto e = edit::applyEdits(toOccupancyMap(MapImage::fromGrid(mapper_->map(), 0)), *options_.edits);
    if (!e) return Result<io::OccupancyMap>::failure(e.error());
    return e->map;
  }
  return cropToKnown(MapImage::fromGrid(mapper_->map(), 0), kSavedMapMargin);
}

}  // namespace lidarmap::session
