#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/result.h"
#include "costmap/inflation_layer.h"
#include "costmap/layered_costmap.h"
#include "costmap/obstacle_layer.h"
#include "costmap/static_layer.h"

namespace lidarmap::costmap {

enum class LayerKind { kStatic, kObstacle, kInflation };

// Everything a costmap_2d / nav2_costmap_2d parameter file can say that this costmap uses.
struct CostmapParams {
  CostmapOptions costmap;
  StaticLayerOptions static_layer;
  ObstacleLayerOptions obstacle_layer;
  InflationOptions inflation_layer;
  // The layers in order (the file's `plugins`); without `plugins` all three (costmap_2d's
  // pre-Hydro layout), or obstacle and inflation with `static_map: false`.
  std::vector<LayerKind> plugins = {LayerKind::kStatic, LayerKind::kObstacle,
                                    LayerKind::kInflation};
};

struct LoadedCostmapParams {
  CostmapParams params;
  // Things that load but are not used as the file may mean (a second observation source, a
  // plugin of a type we do not have).
  std::vector<std::string> warnings;
};

// Checks every option; the message names the key.
Status validate(const CostmapParams& params);

// Reads a costmap_2d (ROS 1) or nav2_costmap_2d (ROS 2) parameter file:
//  - the costmap keys at the top: resolution, width, height, origin_x, origin_y, rolling_window,
//    track_unknown_space, robot_radius or footprint ("[[x, y], ...]" text or a YAML list),
//    footprint_padding, static_map, plugins, observation_sources;
//  - the layer keys at the top (the old flat layout: obstacle_range, raytrace_range,
//    inflation_radius, cost_scaling_factor, ...) or in layer sections (static_layer:,
//    obstacle_layer:, inflation_layer:, or the names `plugins` gives, recognised by their type:
//    StaticLayer, ObstacleLayer / VoxelLayer, InflationLayer); sections win over the top;
//  - observation sources (the sections `observation_sources` names, at the top or in the
//    obstacle section): the first LaserScan source's marking, clearing, ranges and inf_is_valid.
// The costmap may sit under a `global_costmap:` / `local_costmap:` / `costmap:` key, and in
// nav2 files under `<name>: ros__parameters:`; `section` picks one when the file has several.
// Keys of costmap_2d that mean nothing here (frames, rates, topics, 3D limits: see
// ignoredCostmapKeys) are accepted and ignored; any other key is an error naming it.
Result<LoadedCostmapParams> parseCostmapParams(const std::string& yaml_text,
                                               const std::string& section = "");
Result<LoadedCostmapParams> loadCostmapParams(const std::string& path,
                                              const std::string& section = "");
// YAML that parseCostmapParams reads back to the same params (nav2-style layer sections, for
// the layers in `plugins` only).
std::string formatCostmapParams(const CostmapParams& params);

// The documented costmap_2d / nav2_costmap_2d keys that are accepted and ignored, as
// "scope.key" (scope: costmap, static_layer, obstacle_layer, inflation_layer, source).
std::vector<std::string> ignoredCostmapKeys();

// The lab robot: its 0.62 m x 0.38 m footprint and inflation_radius 0.2 m; the rest default.
CostmapParams labRobotCostmapParams();

// A LayeredCostmap with the params' layers in order, named "static", "obstacle", "inflation".
std::unique_ptr<LayeredCostmap> buildLayeredCostmap(const CostmapParams& params);

}  // namespace lidarmap::costmap
