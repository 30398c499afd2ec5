#include "slam/mappers/odometry_adapter.h"

#include <cmath>
#include <memory>
#include <string>

namespace lidarmap::slam {

namespace {

GridUpdateOptions gridOptions(const OdometryMapperOptions& o) {
  GridUpdateOptions g;
  g.update_factor_free = o.update_factor_free;
  g.update_factor_occupied = o.update_factor_occupied;
  return g;
}

// The grid's options as HectorOptions, so that Hector's validate() checks their ranges.
HectorOptions asHector(const OdometryMapperOptions& o) {
  HectorOptions h;
  h.map_resolution = o.map_resolution;
  h.update_factor_free = o.update_factor_free;
  h.update_factor_occupied = o.update_factor_occupied;
  h.map_update_distance_thresh = o.map_update_distance_thresh;
  h.map_update_angle_thresh = o.map_update_angle_thresh;
  h.laser_min_dist = o.laser_min_dist;
  h.laser_max_dist = o.laser_max_dist;
  return h;
}

std::shared_ptr<const StructOptions<OdometryMapperOptions>::Traits> odometryTraits() {
  static const auto traits = [] {
    auto t = std::make_shared<StructOptions<OdometryMapperOptions>::Traits>();
    using F = OdometryMapperOptions;
    t->fields = {
        numberField<F>(
            realSpec("kf_dist_linear", 0.0, 5.0, 0.05, 2, "m",
                     "Distance moved from the keyframe (m) before the scan matcher "
                     "takes a new one"),
            [](auto& o) -> auto& { return o.matcher.kf_dist_linear; }),
        numberField<F>(
            realSpec("kf_dist_angular", 0.0, 3.14, 0.05, 4, "rad",
                     "Angle turned from the keyframe (rad) before the scan matcher "
                     "takes a new one"),
            [](auto& o) -> auto& { return o.matcher.kf_dist_angular; }),
        numberField<F>(
            boolSpec("use_odometry",
                     "Use a recording's wheel odometry increment as the matcher's "
                     "prior (without it the last motion is continued)"),
            [](auto& o) -> auto& { return o.use_odometry; }),
    };
    t->validate = [](const F& o) { return validate(o); };
    t->load = [](const std::string& path) -> Result<F> {
      Result<ScanMatcherOdometryOptions> matcher = loadScanMatcherOdometryOptions(path);
      if (!matcher) return Result<F>::failure(matcher.error());
      F o;
      o.matcher = *matcher;
      return o;
    };
    t->resolution = [](const F& o) { return o.map_resolution; };
    t->set_resolution = [](F& o, double r) { o.map_resolution = r; };
    t->check_odometry = [](const F& o, bool has_odometry, std::string* warning) {
      if (o.use_odometry && !has_odometry && warning)
        *warning = "use_odometry, but the recording has no odometry";
      return Status::success();
    };
    return t;
  }();
  return traits;
}

}  // namespace

Status validate(const OdometryMapperOptions& o) {
  if (Status s = validate(o.matcher); !s) return s;
  return validate(asHector(o));
}

OdometryAdapter::OdometryAdapter(const OdometryMapperOptions& options)
    : options_(options),
      matcher_(options.matcher),
      grid_(options.map_resolution, 20.0, gridOptions(options)) {}

Pose2D OdometryAdapter::process(const LaserScan& scan, const std::optional<Pose2D>& odometry) {
  std::optional<Pose2D> prior;
  if (options_.use_odometry && odometry && last_odometry_)
    prior = last_odometry_->inverse().compose(*odometry);
  const Pose2D p = matcher_.process(scan, prior);
  if (!last_update_ ||
      std::hypot(p.x - last_update_->x, p.y - last_update_->y) >=
          options_.map_update_distance_thresh ||
      std::abs(normalizeAngle(p.theta - last_update_->theta)) >= options_.map_update_angle_thresh) {
    grid_.update(scan, p, options_.laser_min_dist, options_.laser_max_dist);
    last_update_ = p;
    ++map_updates_;
  }
  if (odometry) last_odometry_ = odometry;
  poses_.push_back(p);
  return p;
}

MapperCounters OdometryAdapter::counters() const {
  const ScanMatcherOdometryStats& s = matcher_.stats();
  return {
      {"keyframes", std::to_string(s.keyframes), "keyframes",
       "Keyframes taken (the first scan's included)"},
      {"failed", std::to_string(s.failed), "failed",
       "Matches rejected (too few pairings, too large a correction): the guess was kept",
       s.failed > 0},
      {"not_converged", std::to_string(s.not_converged), "",
       "Matches that used all max_iterations (their result is still used)"},
  };
}

MapperType odometryMapperType() {
  MapperType t;
  t.name = "odometry";
  t.title = "Laser odometry";
  t.description = "Keyframe point-to-line ICP alone, its scans in a grid: to compare against";
  t.options_file = "laser_scan_matcher";
  t.defaults = [] {
    return std::make_unique<StructOptions<OdometryMapperOptions>>(odometryTraits(),
                                                                  OdometryMapperOptions{});
  };
  t.make = [](const MapperOptions& o) -> std::unique_ptr<Mapper> {
    const auto* options = dynamic_cast<const StructOptions<OdometryMapperOptions>*>(&o);
    if (!options) return nullptr;
    return std::make_unique<OdometryAdapter>(options->value);
  };
  return t;
}

}  // namespace lidarmap::slam
