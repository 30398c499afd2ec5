#include "slam/mappers/rbpf_adapter.h"

#include <cinttypes>
#include <cstdio>
#include <string>
#include <utility>

namespace lidarmap::slam {

namespace {

// The texts parseRbpfOdometrySource() takes.
const std::vector<std::string>& odometrySourceNames() {
  static const std::vector<std::string> names = {"auto",        "wheel", "wheel+hector",
                                                 "wheel+laser", "laser", "laser+wheel"};
  return names;
}

std::string odometrySourceName(RbpfOdometrySource source) {
  for (const std::string& n : odometrySourceNames())
    if (parseRbpfOdometrySource(n) == source) return n;
  return "?";
}

std::shared_ptr<const StructOptions<RbpfMapperOptions>::Traits> rbpfTraits() {
  static const auto traits = [] {
    auto t = std::make_shared<StructOptions<RbpfMapperOptions>::Traits>();
    using F = RbpfMapperOptions;
    OptionField<F> source;
    source.spec = choiceSpec("odometry_source", odometrySourceNames(),
                             "What the filter runs on: auto (wheel+hector where the recording "
                             "has wheel odometry, else laser), wheel, wheel+hector (the wheels "
                             "for the motion, a Hector tracker between updates), wheel+laser "
                             "(the same with the keyframe scan matcher), laser, or laser+wheel "
                             "(the scan matcher seeded with the wheels)");
    source.get = [](const F& o) { return OptionValue(odometrySourceName(o.odometry_source)); };
    source.set = [](F& o, const OptionValue& v) {
      o.odometry_source = *parseRbpfOdometrySource(std::get<std::string>(v));
    };
    t->fields = {
        numberField<F>(
            intSpec("particles", 1, 1000,
                    "Number of particles (1..1000), each with its own map: time and "
                    "memory grow with it"),
            [](auto& o) -> auto& { return o.filter.particles; }),
        numberField<F>(
            realSpec("linearUpdate", 0.0, 10.0, 0.1, 2, "m",
                     "Distance moved (m, >= 0) before the next filter update "
                     "(matching, weighting, resampling, map update); in between the "
                     "particles follow the odometry"),
            [](auto& o) -> auto& { return o.filter.linearUpdate; }),
        numberField<F>(
            realSpec("angularUpdate", 0.0, 3.14, 0.05, 2, "rad",
                     "Angle turned (rad, >= 0) before the next filter update"),
            [](auto& o) -> auto& { return o.filter.angularUpdate; }),
        numberField<F>(
            realSpec("resampleThreshold", 0.0, 1.0, 0.05, 2, "",
                     "Resample when N_eff = 1 / sum(w^2) falls below this fraction "
                     "(0..1) of the particles"),
            [](auto& o) -> auto& { return o.filter.resampleThreshold; }),
        std::move(source),
        numberField<F>(
            intSpec("threads", 1, 64,
                    "Worker threads for the per-particle work (the result does not "
                    "depend on them)",
                    false),
            [](auto& o) -> auto& { return o.filter.threads; }),
    };
    t->validate = [](const F& o) {
      if (Status s = validate(o.filter); !s) return s;
      if (Status s = validate(o.laser); !s) return Status::failure("laser odometry: " + s.error());
      return Status::success();
    };
    // A gmapping file sets the filter; the odometry chain keeps its defaults.
    t->load = [](const std::string& path) -> Result<F> {
      Result<RbpfOptions> filter = loadRbpfOptions(path);
      if (!filter) return Result<F>::failure(filter.error());
      F o;
      o.filter = *filter;
      return o;
    };
    t->resolution = [](const F& o) { return o.filter.delta; };
    t->set_resolution = [](F& o, double r) { o.filter.delta = r; };
    t->check_odometry = [](const F& o, bool has_odometry, std::string*) {
      const bool needs_wheels = o.odometry_source == RbpfOdometrySource::kWheel ||
                                o.odometry_source == RbpfOdometrySource::kLaserOnWheel ||
                                o.odometry_source == RbpfOdometrySource::kWheelLaser ||
                                o.odometry_source == RbpfOdometrySource::kWheelHector;
      if (needs_wheels && !has_odometry) {
        return Status::failure("the recording has no wheel odometry, which odometry_source " +
                               odometrySourceName(o.odometry_source) +
                               " needs; use odometry_source laser (or auto)");
      }
      return Status::success();
    };
    return t;
  }();
  return traits;
}

}  // namespace

RbpfAdapter::RbpfAdapter(const RbpfMapperOptions& options)
    : filter_(options.filter), odometry_(options.odometry_source, options.laser) {}

Pose2D RbpfAdapter::process(const LaserScan& scan, const std::optional<Pose2D>& odometry) {
  const Pose2D chained = odometry_.process(scan, odometry);
  return filter_.process(scan, chained, odometry_.localPose());
}

const OccupancyGrid& RbpfAdapter::map() const {
  if (!grid_ || grid_revision_ != mapRevision()) {
    // Before the first scan the filter has no particles, so no best one: an empty grid.
    grid_ = std::make_unique<OccupancyGrid>(filter_.stats().scans == 0
                                                ? OccupancyGrid(filter_.options().delta)
                                                : filter_.map().toOccupancyGrid());
    grid_revision_ = mapRevision();
  }
  return *grid_;
}

MapperCounters RbpfAdapter::counters() const {
  const RbpfStats& s = filter_.stats();
  char memory[32];
  std::snprintf(memory, sizeof memory, "%.1f", filter_.memoryBytes() / 1048576.0);
  return {
      {"particles", std::to_string(filter_.options().particles), "particles",
       "Particles, each with its own map"},
      {"resamplings", std::to_string(s.resamplings), "resamplings",
       "Resamplings (N_eff fell below resampleThreshold)"},
      {"updates", std::to_string(s.updates), "updates",
       "Filter updates (matching, weighting, map update after linearUpdate / angularUpdate)"},
      {"odometry", odometry_.describe(), "", "What the filter ran on"},
      {"wheel_fallbacks", std::to_string(odometry_.wheelFallbacks()), "",
       "Scans for which the wheels' increment replaced the scan matcher's or tracker's"},
      {"local_motion", std::to_string(s.local_motion), "",
       "Updates whose motion was the tracker's, the wheels being too far off"},
      {"map_memory_mb", memory, "", "Memory the particles' maps hold, MB (shared tiles once)"},
  };
}

int RbpfAdapter::hypotheses(std::vector<Pose2D>* poses) const {
  poses->clear();
  if (filter_.stats().scans == 0) return -1;
  poses->reserve(filter_.particles().size());
  for (const RbpfParticle& p : filter_.particles()) poses->push_back(p.pose);
  return filter_.bestIndex();
}

MapperType rbpfMapperType() {
  MapperType t;
  t.name = "rbpf";
  t.title = "Particle filter";
  t.description =
      "gmapping-style Rao-Blackwellized particle filter on the wheel odometry, a Hector "
      "tracker between its updates (laser odometry without wheels)";
  t.options_file = "gmapping";
  t.defaults = [] {
    return std::make_unique<StructOptions<RbpfMapperOptions>>(rbpfTraits(), RbpfMapperOptions{});
  };
  t.make = [](const MapperOptions& o) -> std::unique_ptr<Mapper> {
    const auto* options = dynamic_cast<const StructOptions<RbpfMapperOptions>*>(&o);
    if (!options) return nullptr;
    return std::make_unique<RbpfAdapter>(options->value);
  };
  return t;
}

}  // namespace lidarmap::slam
