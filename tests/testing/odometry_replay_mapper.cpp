#include "testing/odometry_replay_mapper.h"

#include <yaml-cpp/yaml.h>

#include <map>
#include <memory>

#include "common/yaml_options.h"

namespace lidarmap::testing {

namespace {

Status validate(const OdometryReplayOptions& o) {
  if (!(o.resolution >= 0.02 && o.resolution <= 0.2))
    return Status::failure("resolution: 0.02..0.2");
  if (o.map_every < 1 || o.map_every > 100) return Status::failure("map_every: 1..100");
  if (o.rewrite_at < 0) return Status::failure("rewrite_at: >= 0");
  return Status::success();
}

Result<OdometryReplayOptions> parse(const std::string& text) {
  OdometryReplayOptions o;
  const std::map<std::string, YamlSetter> setters = {
      {"resolution", [&](const YAML::Node& n) { o.resolution = n.as<double>(); }},
      {"map_every", [&](const YAML::Node& n) { o.map_every = n.as<int>(); }},
      {"rewrite_at", [&](const YAML::Node& n) { o.rewrite_at = n.as<int>(); }},
      {"rewrite_shift", [&](const YAML::Node& n) { o.rewrite_shift = n.as<double>(); }},
  };
  if (Status s = applyYamlOptions(text, setters, "test mapper options: resolution, map_every"); !s)
    return Result<OdometryReplayOptions>::failure(s.error());
  if (Status s = validate(o); !s) return Result<OdometryReplayOptions>::failure(s.error());
  return o;
}

using Options = slam::StructOptions<OdometryReplayOptions>;

std::shared_ptr<const Options::Traits> traits() {
  static const auto t = [] {
    auto t = std::make_shared<Options::Traits>();
    using F = OdometryReplayOptions;
    t->fields = {
        slam::numberField<F>(
            slam::intSpec("map_every", 1, 100, "Every N-th scan goes into the map"),
            [](auto& o) -> auto& { return o.map_every; }),
        slam::numberField<F>(
            slam::intSpec("rewrite_at", 0, 1000000,
                          "The scan at which the whole history moves (0: never)", false),
            [](auto& o) -> auto& { return o.rewrite_at; }),
    };
    t->validate = [](const F& o) { return validate(o); };
    t->load = [](const std::string& path) { return loadOptionsFile(path, &parse); };
    t->resolution = [](const F& o) { return o.resolution; };
    t->set_resolution = [](F& o, double r) { o.resolution = r; };
    t->check_odometry = [](const F&, bool has_odometry, std::string*) {
      return has_odometry ? Status::success()
                          : Status::failure("the test mapper needs the recording's odometry");
    };
    return t;
  }();
  return t;
}

}  // namespace

OdometryReplayMapper::OdometryReplayMapper(const OdometryReplayOptions& options)
    : options_(options), grid_(options.resolution) {}

void OdometryReplayMapper::integrate(const LaserScan& scan, const Pose2D& pose) {
  grid_.update(scan, pose, 0.0, 30.0);
  ++revision_;
}

Pose2D OdometryReplayMapper::process(const LaserScan& scan, const std::optional<Pose2D>& odometry) {
  if (odometry) {
    if (!first_odometry_) first_odometry_ = odometry;
    last_ = first_odometry_->inverse().compose(*odometry);
  }
  poses_.push_back(last_);
  if ((poses_.size() - 1) % static_cast<std::size_t>(options_.map_every) == 0) {
    mapped_.push_back(scan);
    mapped_at_.push_back(poses_.size() - 1);
    integrate(scan, last_);
  }
  if (options_.rewrite_at > 0 && poses_.size() == static_cast<std::size_t>(options_.rewrite_at)) {
    // Every pose moves; the map is rebuilt from the moved poses, not patched.
    for (Pose2D& p : poses_) p.x += options_.rewrite_shift;
    last_.x += options_.rewrite_shift;
    if (first_odometry_)
      *first_odometry_ = first_odometry_->compose(Pose2D{-options_.rewrite_shift, 0, 0});
    grid_ = slam::OccupancyGrid(options_.resolution);
    for (std::size_t k = 0; k < mapped_.size(); ++k) integrate(mapped_[k], poses_[mapped_at_[k]]);
    ++rewrites_;
  }
  return poses_.back();
}

slam::MapperCounters OdometryReplayMapper::counters() const {
  return {
      {"integrated", std::to_string(mapped_.size()), "integrated", "Scans in the map"},
      {"rewrites", std::to_string(rewrites_), "", "Times the whole history moved"},
  };
}

void registerOdometryReplayMapper() {
  slam::MapperType t;
  t.name = kOdometryReplayMapper;
  t.title = "Odometry replay (test)";
  t.description = "The recording's odometry as the trajectory (a test mapper)";
  t.options_file = "the test mapper";
  t.defaults = [] { return std::make_unique<Options>(traits(), OdometryReplayOptions{}); };
  t.make = [](const slam::MapperOptions& o) -> std::unique_ptr<slam::Mapper> {
    const auto* options = dynamic_cast<const Options*>(&o);
    if (!options) return nullptr;
    return std::make_unique<OdometryReplayMapper>(options->value);
  };
  // A second call finds the name taken: nothing to do.
  slam::MapperRegistry::global().add(std::move(t));
}

}  // namespace lidarmap::testing
