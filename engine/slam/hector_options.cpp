#include "slam/hector_options.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "common/yaml_options.h"

namespace lidarmap::slam {

Status validate(const HectorOptions& o) {
  auto bad = [](const char* key, const std::string& why) {
    return Status::failure(std::string(key) + ": " + why);
  };
  if (!(o.map_resolution >= 0.02 && o.map_resolution <= 0.2))
    return bad("map_resolution", "must be 0.02..0.2 m");
  if (o.map_multi_res_levels < 1 || o.map_multi_res_levels > 6)
    return bad("map_multi_res_levels", "must be 1..6");
  if (!(o.update_factor_free > 0 && o.update_factor_free < 0.5))
    return bad("update_factor_free", "must be in (0, 0.5)");
  if (!(o.update_factor_occupied > 0.5 && o.update_factor_occupied < 1))
    return bad("update_factor_occupied", "must be in (0.5, 1)");
  if (!(o.map_update_distance_thresh >= 0))
    return bad("map_update_distance_thresh", "must be >= 0");
  if (!(o.map_update_angle_thresh >= 0)) return bad("map_update_angle_thresh", "must be >= 0");
  if (!(o.laser_min_dist >= 0)) return bad("laser_min_dist", "must be >= 0");
  if (!(o.laser_max_dist > o.laser_min_dist))
    return bad("laser_max_dist", "must be > laser_min_dist");
  if (o.iterations_fine < 1 || o.iterations_fine > 50)
    return bad("iterations_fine", "must be 1..50");
  if (o.iterations_coarse < 1 || o.iterations_coarse > 50)
    return bad("iterations_coarse", "must be 1..50");
  if (!(o.velocity_window >= 0)) return bad("velocity_window", "must be >= 0");
  if (!(o.angular_velocity_window >= 0)) return bad("angular_velocity_window", "must be >= 0");
  if (!(o.max_velocity_linear > 0)) return bad("max_velocity_linear", "must be > 0");
  if (!(o.max_velocity_angular > 0)) return bad("max_velocity_angular", "must be > 0");
  if (!(o.recovery_score_ratio > 0 && o.recovery_score_ratio <= 1))
    return bad("recovery_score_ratio", "must be in (0, 1]");
  if (!(o.recovery_search_linear >= 0 && o.recovery_search_linear <= 5))
    return bad("recovery_search_linear", "must be 0..5 m");
  if (!(o.recovery_search_angular >= 0 && o.recovery_search_angular <= 3.2))
    return bad("recovery_search_angular", "must be 0..pi rad");
  if (!(o.max_jump_linear > 0)) return bad("max_jump_linear", "must be > 0");
  if (!(o.max_jump_angular > 0)) return bad("max_jump_angular", "must be > 0");
  if (!(o.no_return_clear_distance >= 0)) return bad("no_return_clear_distance", "must be >= 0");
  if (!(o.prior_weight_linear >= 0)) return bad("prior_weight_linear", "must be >= 0");
  if (!(o.prior_weight_angular >= 0)) return bad("prior_weight_angular", "must be >= 0");
  if (!(o.odometry_prior_weight_linear >= 0))
    return bad("odometry_prior_weight_linear", "must be >= 0");
  if (!(o.odometry_prior_weight_angular >= 0))
    return bad("odometry_prior_weight_angular", "must be >= 0");
  if (!(o.unobservable_ratio >= 0 && o.unobservable_ratio <= 1))
    return bad("unobservable_ratio", "must be 0..1");
  if (!(o.cruise_velocity_window >= 0 && o.cruise_velocity_window <= 60))
    return bad("cruise_velocity_window", "must be 0..60 s");
  if (!(o.cruise_min_span > 0 && o.cruise_min_span <= 60)) return bad("cruise_min_span", "must be in (0, 60] s");
  if (!(o.cruise_segment_turn > 0 && o.cruise_segment_turn <= 3.2))
    return bad("cruise_segment_turn", "must be in (0, pi] rad");
  if (!(o.cruise_min_conditioning >= 0 && o.cruise_min_conditioning <= 1))
    return bad("cruise_min_conditioning", "must be 0..1");
  if (!(o.cruise_turn_rate > 0)) return bad("cruise_turn_rate", "must be > 0 rad/s");
  if (!(o.max_map_cells >= 1e4)) return bad("max_map_cells", "must be >= 10000");
  if (!(o.endpoint_connect_distance >= 0 && o.endpoint_connect_distance <= 2))
    return bad("endpoint_connect_distance", "must be 0..2 m");
  return Status::success();
}

Result<HectorOptions> parseHectorOptions(const std::string& text) {
  HectorOptions o;
  std::map<std::string, std::function<void(const YAML::Node&)>> setters = {
      {"map_resolution", [&](const YAML::Node& n) { o.map_resolution = n.as<double>(); }},
      {"map_multi_res_levels", [&](const YAML::Node& n) { o.map_multi_res_levels = n.as<int>(); }},
      {"update_factor_free", [&](const YAML::Node& n) { o.update_factor_free = n.as<double>(); }},
      {"update_factor_occupied",
       [&](const YAML::Node& n) { o.update_factor_occupied = n.as<double>(); }},
      {"map_update_distance_thresh",
       [&](const YAML::Node& n) { o.map_update_distance_thresh = n.as<double>(); }},
      {"map_update_angle_thresh",
       [&](const YAML::Node& n) { o.map_update_angle_thresh = n.as<double>(); }},
      {"laser_min_dist", [&](const YAML::Node& n) { o.laser_min_dist = n.as<double>(); }},
      {"laser_max_dist", [&](const YAML::Node& n) { o.laser_max_dist = n.as<double>(); }},
      {"iterations_fine", [&](const YAML::Node& n) { o.iterations_fine = n.as<int>(); }},
      {"iterations_coarse", [&](const YAML::Node& n) { o.iterations_coarse = n.as<int>(); }},
      {"use_odometry", [&](const YAML::Node& n) { o.use_odometry = n.as<bool>(); }},
      {"constant_velocity_prior",
       [&](const YAML::Node& n) { o.constant_velocity_prior = n.as<bool>(); }},
      {"velocity_window", [&](const YAML::Node& n) { o.velocity_window = n.as<double>(); }},
      {"angular_velocity_window",
       [&](const YAML::Node& n) { o.angular_velocity_window = n.as<double>(); }},
      {"max_velocity_linear", [&](const YAML::Node& n) { o.max_velocity_linear = n.as<double>(); }},
      {"max_velocity_angular",
       [&](const YAML::Node& n) { o.max_velocity_angular = n.as<double>(); }},
      {"recovery_enabled", [&](const YAML::Node& n) { o.recovery_enabled = n.as<bool>(); }},
      {"recovery_score_ratio",
       [&](const YAML::Node& n) { o.recovery_score_ratio = n.as<double>(); }},
      {"recovery_search_linear",
       [&](const YAML::Node& n) { o.recovery_search_linear = n.as<double>(); }},
      {"recovery_search_angular",
       [&](const YAML::Node& n) { o.recovery_search_angular = n.as<double>(); }},
      {"max_jump_linear", [&](const YAML::Node& n) { o.max_jump_linear = n.as<double>(); }},
      {"max_jump_angular", [&](const YAML::Node& n) { o.max_jump_angular = n.as<double>(); }},
      {"no_return_clear_distance",
       [&](const YAML::Node& n) { o.no_return_clear_distance = n.as<double>(); }},
      {"prior_weight_linear", [&](const YAML::Node& n) { o.prior_weight_linear = n.as<double>(); }},
      {"prior_weight_angular",
       [&](const YAML::Node& n) { o.prior_weight_angular = n.as<double>(); }},
      {"odometry_prior_weight_linear",
       [&](const YAML::Node& n) { o.odometry_prior_weight_linear = n.as<double>(); }},
      {"odometry_prior_weight_angular",
       [&](const YAML::Node& n) { o.odometry_prior_weight_angular = n.as<double>(); }},
      {"max_map_cells", [&](const YAML::Node& n) { o.max_map_cells = n.as<double>(); }},
      {"normal_projection", [&](const YAML::Node& n) { o.normal_projection = n.as<bool>(); }},
      {"unobservable_ratio", [&](const YAML::Node& n) { o.unobservable_ratio = n.as<double>(); }},
      {"unobservable_odometry",
       [&](const YAML::Node& n) { o.unobservable_odometry = n.as<bool>(); }},
      {"cruise_velocity_window",
       [&](const YAML::Node& n) { o.cruise_velocity_window = n.as<double>(); }},
      {"cruise_min_span", [&](const YAML::Node& n) { o.cruise_min_span = n.as<double>(); }},
      {"cruise_segment_turn",
       [&](const YAML::Node& n) { o.cruise_segment_turn = n.as<double>(); }},
      {"cruise_min_conditioning",
       [&](const YAML::Node& n) { o.cruise_min_conditioning = n.as<double>(); }},
      {"cruise_turn_rate", [&](const YAML::Node& n) { o.cruise_turn_rate = n.as<double>(); }},
      {"endpoint_connect_distance",
       [&](const YAML::Node& n) { o.endpoint_connect_distance = n.as<double>(); }},
  };
  if (auto s = applyYamlOptions(
          text, setters,
          "hector options: map_resolution, map_multi_res_levels, update_factor_free, ...");
      !s) {
    return Result<HectorOptions>::failure(s.error());
  }
  if (auto s = validate(o); !s) return Result<HectorOptions>::failure(s.error());
  return o;
}

Result<HectorOptions> loadHectorOptions(const std::string& path) {
  return loadOptionsFile(path, &parseHectorOptions);
}

}  // namespace lidarmap::slam
