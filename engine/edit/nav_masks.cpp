#include "edit/nav_masks.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "common/pending_file.h"

namespace lidarmap::edit {

namespace {

io::OccupancyMap emptyMask(const io::OccupancyMap& map) {
  io::OccupancyMap m = map;
  m.data.assign(map.data.size(), io::OccupancyMap::kFree);
  return m;
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  std::string t = s.str();
  if (t.find_first_of(".e") == std::string::npos) t += ".0";  // ROS parameters: a double
  return t;
}

}  // namespace

io::OccupancyMap keepoutMask(const EditedMap& edited) {
  io::OccupancyMap m = emptyMask(edited.map);
  for (const Zone& z : edited.zones) {
    if (z.kind != EditKind::kKeepoutZone) continue;
    for (std::size_t k : polygonCells(m, z.polygon)) m.data[k] = io::OccupancyMap::kOccupied;
  }
  return m;
}

FilterInfo keepoutFilterInfo() { return FilterInfo{}; }

SpeedMask speedMask(const EditedMap& edited) {
  SpeedMask out;
  out.mask = emptyMask(edited.map);
  out.info.mask_topic = "/speed_filter_mask";
  out.info.base = 0.0;
  if (edited.speed_type == SpeedLimitType::kPercent) {
    out.info.type = 1;
    out.info.multiplier = 1.0;
  } else {
    out.info.type = 2;
    double fastest = 0.0;
    for (const Zone& z : edited.zones)
      if (z.kind == EditKind::kSpeedZone) fastest = std::max(fastest, z.speed);
    out.info.multiplier = std::max(0.01, fastest / 100.0);
  }
  for (const Zone& z : edited.zones) {
    if (z.kind != EditKind::kSpeedZone) continue;
    const long v = std::clamp(std::lround((z.speed - out.info.base) / out.info.multiplier), 1L, 100L);
    for (std::size_t k : polygonCells(out.mask, z.polygon)) out.mask.data[k] = static_cast<int8_t>(v);
  }
  return out;
}

double speedLimit(const FilterInfo& info, int mask_value) {
  if (mask_value <= 0) return 0.0;
  return info.base + info.multiplier * mask_value;
}

std::string formatFilterParams(const FilterInfo& info, const std::string& mask_yaml,
                               const std::string& filter_info_topic) {
  std::ostringstream y;
  y << "# Nav2 costmap filter: launch nav2_map_server's map_server as filter_mask_server and\n"
    << "# nav2_map_server's costmap_filter_info_server with these parameters.\n"
    << "filter_mask_server:\n"
    << "  ros__parameters:\n"
    << "    frame_id: \"map\"\n"
    << "    topic_name: \"" << info.mask_topic << "\"\n"
    << "    yaml_filename: \"" << mask_yaml << "\"\n"
    << "costmap_filter_info_server:\n"
    << "  ros__parameters:\n"
    << "    type: " << info.type << "\n"
    << "    filter_info_topic: \"" << filter_info_topic << "\"\n"
    << "    mask_topic: \"" << info.mask_topic << "\"\n"
    << "    base: " << number(info.base) << "\n"
    << "    multiplier: " << number(info.multiplier) << "\n";
  return y.str();
}

NavigationSetPaths navigationSetPaths(const std::string& map_yaml) {
  const std::filesystem::path p(map_yaml);
  const std::string stem = (p.parent_path() / p.stem()).string();
  return {map_yaml, stem + "_keepout_mask.yaml", stem + "_speed_mask.yaml",
          stem + "_keepout_filter.yaml", stem + "_speed_filter.yaml"};
}

Result<NavigationSetPaths> exportNavigationSet(const EditedMap& edited, const std::string& map_yaml,
                                               const io::MapSaveOptions& map_options,
                                               const ProgressCallback& progress) {
  using R = Result<NavigationSetPaths>;
  const NavigationSetPaths paths = navigationSetPaths(map_yaml);
  if (Status s = io::saveMap(edited.map, paths.map, map_options, progressPart(progress, 0.0, 0.6)); !s)
    return R::failure(s.error());
  io::MapSaveOptions trinary;  // 100 -> 0 (black, keepout), 0 -> 254
  if (Status s = io::saveMap(keepoutMask(edited), paths.keepout_mask, trinary); !s)
    return R::failure(s.error());
  if (!keepGoing(progress, 0.75)) return R::failure(cancelledStatus().error());
  const SpeedMask speed = speedMask(edited);
  io::MapSaveOptions raw;
  raw.mode = io::MapMode::kRaw;
  if (Status s = io::saveMap(speed.mask, paths.speed_mask, raw); !s) return R::failure(s.error());
  const auto name = [](const std::string& path) {
    return std::filesystem::path(path).filename().string();
  };
  PendingFile keepout_params, speed_params;
  if (Status s = keepout_params.write(
          paths.keepout_params,
          formatFilterParams(keepoutFilterInfo(), name(paths.keepout_mask), "/costmap_filter_info"));
      !s) {
    return R::failure(s.error());
  }
  if (Status s = speed_params.write(paths.speed_params,
                                    formatFilterParams(speed.info, name(paths.speed_mask),
                                                       "/speed_filter_info"));
      !s) {
    return R::failure(s.error());
  }
  if (Status s = keepout_params.commit(); !s) return R::failure(s.error());
  if (Status s = speed_params.commit(); !s) return R::failure(s.error());
  syncDirectory(std::filesystem::path(map_yaml).parent_path());
  keepGoing(progress, 1.0);
  return R(paths);
}

}  // namespace lidarmap::edit
