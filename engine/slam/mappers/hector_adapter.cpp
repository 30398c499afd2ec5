#include "slam/mappers/hector_adapter.h"

#include <memory>
#include <string>

namespace lidarmap::slam {

namespace {

std::string count(uint64_t n) { return std::to_string(n); }

// The options the Controls dock shows and flags set by name; ranges as validate(HectorOptions).
std::shared_ptr<const StructOptions<HectorOptions>::Traits> hectorTraits() {
  static const auto traits = [] {
    auto t = std::make_shared<StructOptions<HectorOptions>::Traits>();
    using F = HectorOptions;
    t->fields = {
        numberField<F>(
            intSpec("map_multi_res_levels", 1, 6,
                    "Map levels (1..6), each half the resolution of the one before; "
                    "matching starts on the coarsest"),
            [](auto& o) -> auto& { return o.map_multi_res_levels; }),
        numberField<F>(
            realSpec("map_update_distance_thresh", 0.0, 5.0, 0.05, 2, "m",
                     "Distance moved (m, >= 0) before the map is updated again"),
            [](auto& o) -> auto& { return o.map_update_distance_thresh; }),
        numberField<F>(
            realSpec("map_update_angle_thresh", 0.0, 3.14, 0.05, 2, "rad",
                     "Angle turned (rad, >= 0) before the map is updated again"),
            [](auto& o) -> auto& { return o.map_update_angle_thresh; }),
        numberField<F>(
            realSpec("update_factor_free", 0.0, 0.5, 0.05, 2, "",
                     "Occupancy probability a free reading adds to a cell, in (0, 0.5)"),
            [](auto& o) -> auto& { return o.update_factor_free; }),
        numberField<F>(
            realSpec("update_factor_occupied", 0.5, 1.0, 0.05, 2, "",
                     "Occupancy probability a hit adds to a cell, in (0.5, 1)"),
            [](auto& o) -> auto& { return o.update_factor_occupied; }),
        numberField<F>(
            boolSpec("use_odometry",
                     "Use a recording's wheel odometry as the motion prior of each "
                     "match; without it (or without odometry in the source) the last "
                     "motion is continued"),
            [](auto& o) -> auto& { return o.use_odometry; }),
    };
    t->validate = [](const HectorOptions& o) { return validate(o); };
    t->load = [](const std::string& path) { return loadHectorOptions(path); };
    t->resolution = [](const HectorOptions& o) { return o.map_resolution; };
    t->set_resolution = [](HectorOptions& o, double r) { o.map_resolution = r; };
    t->check_odometry = [](const HectorOptions& o, bool has_odometry, std::string* warning) {
      if (o.use_odometry && !has_odometry && warning)
        *warning = "use_odometry, but the recording has no odometry";
      return Status::success();
    };
    return t;
  }();
  return traits;
}

}  // namespace

MapperCounters HectorAdapter::counters() const {
  const HectorStats& s = mapper_.stats();
  return {
      {"map_updates", count(s.map_updates), "updates",
       "Map updates (the map is updated after the robot moved or turned enough)"},
      {"poor_matches", count(s.poor_matches), "poor",
       "Matches judged poor (a low score or an implausible jump)", s.poor_matches > s.recoveries},
      {"recoveries", count(s.recoveries), "recovered",
       "Poor matches the correlative search recovered"},
      {"unobservable", count(s.unobservable), "",
       "Scans featureless along one direction (the pose there is the motion prior's)"},
  };
}

MapperType hectorMapperType() {
  MapperType t;
  t.name = "hector";
  t.title = "Hector";
  t.description = "Hector-style scan matching on a multi-resolution map, no odometry needed";
  t.options_file = "hector_mapping";
  t.defaults = [] {
    return std::make_unique<StructOptions<HectorOptions>>(hectorTraits(), HectorOptions{});
  };
  t.make = [](const MapperOptions& o) -> std::unique_ptr<Mapper> {
    const auto* options = dynamic_cast<const StructOptions<HectorOptions>*>(&o);
    if (!options) return nullptr;
    return std::make_unique<HectorAdapter>(options->value);
  };
  return t;
}

}  // namespace lidarmap::slam
