#pragma once

// Nav2 costmap-filter masks from an edited map's zones, and the set of files an operator hands
// to a navigation stack: the map, the keepout mask, the speed mask and, for each mask, the
// parameters of Nav2's filter mask server and costmap filter info server.
//
// Masks have the map's size, resolution and origin, cell for cell.
//   keepout mask: 100 (occupied, black) inside keepout zones, 0 (free) elsewhere; trinary PGM.
//     CostmapFilterInfo type 0, base 0.0, multiplier 1.0.
//   speed mask: inside a speed zone the mask value v (1..100) with
//     limit = base + multiplier * v, 0 (no limit, as Nav2's SpeedFilter reads 0) elsewhere; a
//     later zone wins where zones overlap. Raw PGM (`mode: raw`: the pixel is the value, the same
//     under ROS 1 and Nav2 loading rules).
//     type 1 (percent of the maximum speed): base 0.0, multiplier 1.0, v = round(percent);
//     type 2 (absolute, m/s): base 0.0, multiplier = max(0.01, fastest zone / 100) m/s,
//     v = round(limit / multiplier) clamped to 1..100.

#include <string>

#include "common/progress.h"
#include "common/result.h"
#include "edit/apply_edits.h"
#include "io/map_file.h"

namespace lidarmap::edit {

// Nav2's CostmapFilterInfo: the filter type (0 keepout, 1 speed limit in percent, 2 absolute
// speed limit), the mask's topic, and value = base + multiplier * mask value.
struct FilterInfo {
  int type = 0;
  std::string mask_topic = "/keepout_filter_mask";
  double base = 0.0;
  double multiplier = 1.0;
};

io::OccupancyMap keepoutMask(const EditedMap& edited);
FilterInfo keepoutFilterInfo();

struct SpeedMask {
  io::OccupancyMap mask;
  FilterInfo info;
};
SpeedMask speedMask(const EditedMap& edited);

// The limit a speed mask value means (percent or m/s); 0 for "no limit" (mask value 0 or -1).
double speedLimit(const FilterInfo& info, int mask_value);

// The YAML Nav2 launches the two servers with: filter_mask_server (topic_name, yaml_filename:
// `mask_yaml`, frame_id map) and costmap_filter_info_server (type, filter_info_topic,
// mask_topic, base, multiplier), each under ros__parameters.
std::string formatFilterParams(const FilterInfo& info, const std::string& mask_yaml,
                               const std::string& filter_info_topic);

// The files of a navigation set for map `map_yaml` (DIR/NAME.yaml): NAME.yaml + .pgm (the edited
// map, trinary), NAME_keepout_mask.yaml + .pgm, NAME_speed_mask.yaml + .pgm and the parameters
// NAME_keepout_filter.yaml, NAME_speed_filter.yaml.
struct NavigationSetPaths {
  std::string map, keepout_mask, speed_mask, keepout_params, speed_params;
};
NavigationSetPaths navigationSetPaths(const std::string& map_yaml);

// Writes the navigation set of `edited` (each file under a temporary name, renamed into place);
// the edited map with `map_options` (trinary by default). Fails naming the file.
Result<NavigationSetPaths> exportNavigationSet(const EditedMap& edited, const std::string& map_yaml,
                                               const io::MapSaveOptions& map_options = {},
                                               const ProgressCallback& progress = {});

}  // namespace lidarmap::edit
