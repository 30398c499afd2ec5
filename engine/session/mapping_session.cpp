#include "session/mapping_session.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "costmap/static_layer.h"
#include "detect/min_detectable_size.h"
#include "session/recording_player.h"
#include "session/sensor_control.h"

namespace lidarmap::session {

namespace {

bool sameStatus(const SourceStatus& a, const SourceStatus& b) {
  return a.state == b.state && a.message == b.message && a.connected == b.connected &&
         a.finished == b.finished && a.scans == b.scans && a.dropped == b.dropped &&
         a.rejected == b.rejected;
}

}  // namespace

MappingSession::MappingSession(std::unique_ptr<ScanSource> source, SessionOptions options)
    : options_(std::move(options)), source_(std::move(source)), mapper_kind_(options_.mapper) {
  player_ = dynamic_cast<RecordingPlayer*>(source_.get());
  sensor_ = dynamic_cast<SensorControl*>(source_.get());
  map_interval_ = options_.publish_interval;
  scan_filter_.setOptions(options_.scan_filter);  // invalid: start() fails and says why
  makeMapper();
  inflation_ = options_.costmap_params.inflation_layer;
  static_map_ = options_.static_map;
  if (options_.mapping && options_.detect_objects &&
      detect::ObjectDetector::validate(options_.detector).ok() &&
      detect::ObjectTracker::validate(options_.tracker).ok()) {
    detector_ = std::make_unique<detect::ObjectDetector>(options_.detector);
    tracker_ = std::make_unique<detect::ObjectTracker>(options_.tracker);
  }
  if (options_.mapping && options_.point_cloud && validate(options_.cloud).ok())
    cloud_builder_ = std::make_unique<PointCloudBuilder>(options_.cloud);
  if (options_.mapping && options_.costmap && costmap::validate(options_.costmap_params).ok())
    makeCostmap();
  auto first = std::make_shared<Snapshot>();
  first->source = source_->describe();
  first->source_status = source_->status();
  first->replay = replayStatus();
  first->mapping = options_.mapping;
  snapshot_ = std::move(first);
}

MappingSession::~MappingSession() { stop(); }

Status MappingSession::start() {
  if (running_) return Status::success();
  if (options_.mapping) {
    Status valid = mapper_kind_ == MapperKind::kRbpf ? slam::validate(options_.rbpf)
                                                        : slam::validate(options_.hector);
    if (valid && mapper_kind_ == MapperKind::kRbpf)
      valid = slam::validate(options_.laser_odometry);
    if (!valid) {
      auto next = std::make_shared<Snapshot>(*snapshot());
      next->source_status.state = "error";
      next->source_status.message = "mapper options: " + valid.error();
      publish(std::move(next));
      return Status::failure("mapper options: " + valid.error());
    }
    std::string invalid;
    if (const Status v = validate(options_.scan_filter); !v) invalid = v.error();
    if (options_.costmap && invalid.empty()) {
      if (const Status v = costmap::validate(options_.costmap_params); !v)
        invalid = "costmap options: " + v.error();
    }
    if (options_.detect_objects && invalid.empty()) {
      if (const Status v = detect::ObjectDetector::validate(options_.detector); !v)
        invalid = "detector options: " + v.error();
      else if (const Status t = detect::ObjectTracker::validate(options_.tracker); !t)
        invalid = "tracker options: " + t.error();
    }
    if (options_.point_cloud && invalid.empty()) {
      if (const Status v = validate(options_.cloud); !v) invalid = "point cloud options: " + v.error();
    }
    if (!invalid.empty()) {
      auto next = std::make_shared<Snapshot>(*snapshot());
      next->source_status.state = "error";
      next->source_status.message = invalid;
      publish(std::move(next));
      return Status::failure(invalid);
    }
  }
  const Status s = source_->start();
  running_ = s.ok();
  finished_ = false;
  started_at_ = Clock::now();
  recent_.clear();
  auto next = std::make_shared<Snapshot>(*snapshot());
  next->source = source_->describe();  // may name what start() chose, e.g. a port
  next->source_status = source_->status();
  if (!s) {
    if (next->source_status.message.empty()) next->source_status.message = s.error();
    next->source_status.state = "error";
  }
  next->running = running_;
  next->replay = replayStatus();
  publish(std::move(next));
  return s;
}

void MappingSession::stop() {
  if (!running_) return;
  source_->stop();
  running_ = false;
  recent_.clear();
  auto next = std::make_shared<Snapshot>(*snapshot());
  next->source_status = source_->status();
  next->replay = replayStatus();
  next->scans_per_second = 0;
  next->running = false;
  if (hasMapper()) {
    refreshMapping(*next, Clock::now(), true);
    refreshCostmap(*next, Clock::now(), true);
  }
  publish(std::move(next));
}

bool MappingSession::step(std::chrono::milliseconds timeout) {
  if (!running_ || finished_) return false;
  std::optional<LaserScan> scan;
  std::optional<Pose2D> odometry;
  io::RecordedScan tapped;  // what the tap gets besides the scan (filled only when tapped)
  if (player_) {
    if (std::optional<io::RecordedScan> r = player_->nextRecord(timeout)) {
      scan = std::move(r->scan);
      odometry = r->odometry;
      if (tap_) {
        tapped = std::move(*r);
        tapped.scan = LaserScan();
      }
    }
  } else if (sensor_) {
    if (std::optional<sensor::ReceivedScan> r = sensor_->nextReceived(timeout)) {
      scan = std::move(r->scan);
      tapped.raw_telegram = std::move(r->raw);
      tapped.host_stamp = r->host_receive;
    }
  } else {
    scan = source_->next(timeout);
  }
  const Clock::time_point arrival = Clock::now();
  std::shared_ptr<const LaserScan> mapped;
  if (scan && tap_) {
    tapped.scan = *scan;
    tap_(tapped);
  }
  if (scan && hasMapper()) {
    if (std::optional<LaserScan> f = scan_filter_.process(*scan)) {
      mapped = std::make_shared<const LaserScan>(std::move(*f));
      const Pose2D pose = pf_ ? processRbpf(*mapped, odometry) : mapper_->process(*mapped, odometry);
      trajectory_.push_back({mapped->stamp, pose});
      if (cloud_builder_) cloud_builder_->add(*mapped, pose);
      ++mapped_scans_;
    }
  }
  const Clock::time_point now = Clock::now();
  if (scan) {
    ++total_scans_;
    recent_.push_back(now);
  }
  const double rate = currentRate(now);
  SourceStatus status = source_->status();
  if (!scan && status.finished) finished_ = true;

  const std::shared_ptr<const Snapshot> last = snapshot();
  const bool rate_changed = std::abs(rate - last->scans_per_second) >= 0.05;
  if (!scan && !finished_ && !rate_changed && !mappingDue(now) && !costmapDue(now) &&
      sameStatus(status, last->source_status))
    return false;

  auto next = std::make_shared<Snapshot>(*last);
  if (scan) {
    if (mapped) {
      perceive(*mapped, trajectory_.back().pose, *next);
      next->mapped_scan = mapped;
    }
    next->scan = std::make_shared<const LaserScan>(std::move(*scan));
    next->scan_index = total_scans_;
    next->scan_arrival = arrival;
    // Without filters the mapper used the scan as delivered: one object, not two copies.
    if (mapped && options_.scan_filter.mean_filter == false &&
        options_.scan_filter.range_gate == false)
      next->mapped_scan = next->scan;
    recent_scans_.push_back(next->scan);
    if (recent_scans_.size() > kRecentScans) recent_scans_.pop_front();
    next->recent_scans =
        std::make_shared<const ScanList>(recent_scans_.begin(), recent_scans_.end());
  }
  next->dropped = status.dropped;
  next->source_status = std::move(status);
  next->scans_per_second = finished_ ? 0.0 : rate;  // nothing more comes
  next->total_scans = total_scans_;
  next->mapped_scans = mapped_scans_;
  next->filter_stats = scan_filter_.stats();
  next->running = running_ && !finished_;
  next->replay = replayStatus();
  if (pf_) {
    next->mapper_stats = slam::HectorStats{};
    next->mapper_stats.scans = pf_->stats().scans;
    next->mapper_stats.map_updates = pf_->stats().updates;
    auto particles = std::make_shared<std::vector<Pose2D>>();
    for (const slam::RbpfParticle& p : pf_->particles()) particles->push_back(p.pose);
    next->particles = std::move(particles);
    next->best_particle = pf_->bestIndex();
  }
  if (hasMapper()) {
    if (mapper_) next->mapper_stats = mapper_->stats();
    next->has_pose = !trajectory_.empty();
    if (next->has_pose) next->pose = trajectory_.back().pose;
    refreshMapping(*next, now, finished_);
    refreshCostmap(*next, now, finished_);
  }
  publish(std::move(next));
  return scan.has_value();
}

bool MappingSession::mappingDue(Clock::time_point now) const {
  if (!hasMapper()) return false;
  const bool map_due =
      mapUpdates() != imaged_map_updates_ && now - last_map_image_ >= map_interval_;
  const bool path_due =
      trajectory_.size() != published_poses_ && now - last_trajectory_ >= options_.publish_interval;
  return map_due || path_due;
}

void MappingSession::refreshMapping(Snapshot& next, Clock::time_point now, bool force) {
  const uint64_t updates = mapUpdates();
  bool map_rebuilt = false;
  if (updates != imaged_map_updates_ &&
      (force || imaged_map_updates_ == 0 || now - last_map_image_ >= map_interval_)) {
    const Clock::time_point t0 = Clock::now();
    next.map =
        std::make_shared<const MapImage>(MapImage::fromGrid(grid(), ++map_revision_));
    const Clock::duration took = Clock::now() - t0;
    // A zero interval means "every change" (tests, offline runs): no adaptive stretch, which would
    // make what is published depend on the machine's load.
    map_interval_ = options_.publish_interval == Clock::duration::zero()
                        ? Clock::duration::zero()
                        : std::max<Clock::duration>(options_.publish_interval, 5 * took);
    imaged_map_updates_ = updates;
    last_map_image_ = now;
    map_rebuilt = true;
    if (!static_map_) static_map_pending_ = true;  // the static layer follows the same throttle
  }
  if (trajectory_.size() != published_poses_ &&
      (force || map_rebuilt || published_poses_ == 0 ||
       now - last_trajectory_ >= options_.publish_interval)) {
    auto poses = std::make_shared<std::vector<Pose2D>>();
    if (pf_) {
      *poses = pf_->trajectory();  // the best particle's history, corrected by later updates
    } else {
      poses->reserve(trajectory_.size());
      for (const StampedPose& p : trajectory_) poses->push_back(p.pose);
    }
    next.trajectory = std::move(poses);
    published_poses_ = trajectory_.size();
    last_trajectory_ = now;
    // The cloud grows with the trajectory, so it follows the same throttle.
    if (cloud_builder_) next.cloud = std::make_shared<const PointCloud>(cloud_builder_->cloud());
  }
}

void MappingSession::resetMap() {
  if (!options_.mapping) return;
  makeMapper();
  trajectory_.clear();
  trajectory_.shrink_to_fit();
  if (cloud_builder_) cloud_builder_->clear();
  imaged_map_updates_ = 0;
  published_poses_ = 0;
  map_interval_ = options_.publish_interval;
  auto next = std::make_shared<Snapshot>(*snapshot());
  next->map = nullptr;
  next->has_pose = false;
  next->pose = Pose2D{};
  next->trajectory = emptyTrajectory();
  next->cloud = nullptr;
  next->mapper_stats = slam::HectorStats{};
  next->particles = nullptr;
  next->best_particle = -1;
  next->costmap = nullptr;
  next->footprint = nullptr;
  next->objects = nullptr;
  if (costmap_) makeCostmap();
  if (tracker_) tracker_->reset();
  publish(std::move(next));
}

void MappingSession::setMapper(MapperKind kind) {
  if (kind == mapper_kind_) return;
  mapper_kind_ = kind;
  resetMap();
}

void MappingSession::makeMapper() {
  mapper_.reset();
  pf_.reset();
  pf_odometry_.reset();
  pf_grid_.reset();
  pf_grid_updates_ = 0;
  if (!options_.mapping) return;
  if (mapper_kind_ == MapperKind::kRbpf) {
    pf_ = std::make_unique<slam::ParticleFilterMapper>(options_.rbpf);
  } else {
    mapper_ = std::make_unique<slam::HectorMapper>(options_.hector);
  }
}

uint64_t MappingSession::mapUpdates() const {
  if (pf_) return pf_->stats().updates;
  return mapper_ ? mapper_->stats().map_updates : 0;
}

const slam::OccupancyGrid& MappingSession::grid() const {
  if (!pf_) return mapper_->map(0);
  if (!pf_grid_ || pf_grid_updates_ != pf_->stats().updates) {
    pf_grid_ = std::make_unique<slam::OccupancyGrid>(pf_->map().toOccupancyGrid());
    pf_grid_updates_ = pf_->stats().updates;
  }
  return *pf_grid_;
}

Pose2D MappingSession::processRbpf(const LaserScan& scan, const std::optional<Pose2D>& odometry) {
  // Laser odometry with the wheel increment as prior where the recording has some (RbpfOdometry).
  if (!pf_odometry_) pf_odometry_ = std::make_unique<slam::RbpfOdometry>(slam::RbpfOdometrySource::kAuto, options_.laser_odometry);
  const Pose2D motion = pf_odometry_->process(scan, odometry);
  return pf_->process(scan, motion, pf_odometry_->localPose());
}

void MappingSession::makeCostmap() {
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

Status MappingSession::setStaticMap(std::shared_ptr<const io::OccupancyMap> map) {
  if (!costmap_ || !static_layer_) return Status::failure("this session has no static layer");
  if (map) {
    if (Status s = static_layer_->setMap(*map); !s) return s;
    ++static_revision_;
    static_map_pending_ = false;
  } else {
    static_map_pending_ = hasMapper();  // the live map again, at the next update
  }
  static_map_ = std::move(map);
  costmap_dirty_ = true;
  costmap_force_ = true;
  return Status::success();
}

MapperSettings normalized(MapperSettings settings) {
  settings.rbpf.delta = settings.hector.map_resolution;
  return settings;
}

Status validate(const MapperSettings& settings) {
  const MapperSettings s = normalized(settings);
  if (const Status v = slam::validate(s.hector); !v) return Status::failure("Hector: " + v.error());
  if (const Status v = slam::validate(s.rbpf); !v)
    return Status::failure("particle filter: " + v.error());
  return Status::success();
}

MapperSettings MappingSession::mapperSettings() const {
  return normalized({mapper_kind_, options_.hector, options_.rbpf});
}

Status MappingSession::restartMapping(const MapperSettings& settings) {
  if (!options_.mapping) return Status::failure("mapping is off in this session");
  if (const Status s = validate(settings); !s) return Status::failure("mapper options: " + s.error());
  const MapperSettings s = normalized(settings);
  options_.mapper = s.mapper;
  options_.hector = s.hector;
  options_.rbpf = s.rbpf;
  mapper_kind_ = s.mapper;
  resetMap();
  return Status::success();
}

Status MappingSession::restartMapping(const slam::HectorOptions& hector) {
  MapperSettings s = mapperSettings();
  s.hector = hector;
  return restartMapping(s);
}

Status MappingSession::setScanFilter(const ScanFilterOptions& options) {
  if (const Status s = scan_filter_.setOptions(options); !s) return s;
  options_.scan_filter = options;
  auto next = std::make_shared<Snapshot>(*snapshot());
  next->filter_stats = scan_filter_.stats();
  publish(std::move(next));
  return Status::success();
}

Status MappingSession::setFootprint(const costmap::CostmapOptions& footprint) {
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

Status MappingSession::setInflation(double inflation_radius, double cost_scaling_factor) {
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

void MappingSession::perceive(const LaserScan& scan, const Pose2D& pose, Snapshot& next) {
  // The laser's pose stands for the robot's: the mapper tracks the laser, and the lab robot's
  // scanner sits on its centre line.
  if (obstacle_layer_) {
    obstacle_layer_->addScan(scan, pose);
    costmap_dirty_ = true;
  }
  if (costmap_) {
    next.footprint = std::make_shared<const std::vector<costmap::Point2D>>(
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
    next.objects = std::move(objects);
  }
  next.angle_increment = scan.angle_increment;
  for (std::size_t k = 0; k < kMinDetectableRanges.size(); ++k) {
    next.min_detectable[k].range = kMinDetectableRanges[k];
    next.min_detectable[k].size =
        detect::minDetectableSizeAtRange(kMinDetectableRanges[k], scan.angle_increment);
  }
}

bool MappingSession::costmapDue(Clock::time_point now) const {
  if (!costmap_ || !costmap_dirty_ || trajectory_.empty()) return false;
  if (static_layer_ && !static_layer_->hasMap() && !static_map_pending_) return false;
  return costmap_force_ || now - last_costmap_ >= options_.costmap_interval;
}

void MappingSession::refreshCostmap(Snapshot& next, Clock::time_point now, bool force) {
  if (!costmap_ || trajectory_.empty()) return;
  if (static_map_pending_ && static_layer_) {
    if (static_layer_->setMap(costmap::occupancyMapFromGrid(grid())).ok())
      ++static_revision_;
    costmap_dirty_ = true;
  }
  static_map_pending_ = false;
  // Without a static map the costmap has no geometry that matches the map yet.
  if (static_layer_ && !static_layer_->hasMap()) return;
  if (!costmap_dirty_) return;
  if (!force && !costmap_force_ && costmap_revision_ > 0 &&
      now - last_costmap_ < options_.costmap_interval)
    return;
  const Pose2D& pose = trajectory_.back().pose;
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

Result<io::OccupancyMap> MappingSession::currentMap() const {
  if (!hasMapper()) return Result<io::OccupancyMap>::failure("mapping is off in this session");
  if (mapUpdates() == 0) return Result<io::OccupancyMap>::failure("nothing has been mapped yet");
  return cropToKnown(MapImage::fromGrid(grid(), 0), kSavedMapMargin);
}

ReplayStatus MappingSession::replayStatus() const {
  ReplayStatus r;
  if (!player_) return r;
  r.active = true;
  r.position = player_->position();
  r.duration = player_->duration();
  r.speed = player_->speed();
  r.index = player_->index();
  r.size = player_->size();
  r.paused = player_->paused();
  return r;
}

std::shared_ptr<const Snapshot> MappingSession::snapshot() const {
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  return snapshot_;
}

double MappingSession::currentRate(Clock::time_point now) {
  const auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
  const Clock::time_point horizon = now - options_.rate_window;
  while (!recent_.empty() && recent_.front() <= horizon) recent_.pop_front();
  const std::size_t n = recent_.size();
  // While scans keep coming: the mean inter-arrival rate, which (unlike a count in a window)
  // has no +-1 scan of phase error. When they stop for longer than two mean periods: the count
  // in the window, which decays to 0 as the window empties.
  if (n >= 2) {
    const double span = seconds(recent_.back() - recent_.front());
    const double period = span / static_cast<double>(n - 1);
    if (span > 0.0 && seconds(now - recent_.back()) <= 2.0 * period)
      return static_cast<double>(n - 1) / span;
  }
  // Until a full window has passed, divide by the time since start (but at least a fifth of the
  // window, so one early scan is no burst).
  const Clock::duration window = options_.rate_window;
  const Clock::duration elapsed =
      std::clamp<Clock::duration>(now - started_at_, window / 5, window);
  const double window_s = seconds(elapsed);
  return window_s > 0.0 ? static_cast<double>(n) / window_s : 0.0;
}

void MappingSession::publish(std::shared_ptr<Snapshot> next) {
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  next->version = snapshot_->version + 1;
  snapshot_ = std::move(next);
}

}  // namespace lidarmap::session
