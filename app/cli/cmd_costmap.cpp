// lidarmap-cli costmap: layered costmaps (static, obstacle, inflation, master) from a map and,
// optionally, the scans of a recording.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "cli_args.h"
#include "commands.h"
#include "costmap/costmap_file.h"
#include "costmap/costmap_params.h"
#include "costmap/obstacle_layer.h"
#include "costmap/static_layer.h"
#include "io/map_file.h"
#include "io/recording_io.h"
#include "slam/hector_mapper.h"

namespace lidarmap::cli {

int runCostmap(const std::vector<std::string>& argv) {
  Args a(argv, {"map", "input", "options", "section", "out", "topic"}, {"lab-robot"});
  if (a.help() || !a.has("map") || !a.has("out")) {
    std::printf(
        "usage: lidarmap-cli costmap --map MAP.yaml --out DIR [--input REC] [--options FILE.yaml]\n"
        "                            [--section NAME] [--lab-robot]\n"
        "Builds a layered costmap with costmap_2d semantics from a map_server map (the static layer)\n"
        "and, with --input, the scans of a recording (the obstacle layer: marking within obstacle_range,\n"
        "ray-trace clearing within raytrace_range), then the inflation layer, and writes master, static,\n"
        "obstacle and inflation as raw-cost PGM + YAML (mode: raw) and colour PNG into DIR.\n"
        "--options takes a costmap_2d / nav2_costmap_2d parameter file (robot_radius or footprint,\n"
        "footprint_padding, inflation_radius, cost_scaling_factor, obstacle_range, raytrace_range, ...;\n"
        "--section picks global_costmap/local_costmap when the file has both); --lab-robot uses the lab\n"
        "robot (0.62 m x 0.38 m footprint, inflation_radius 0.2). Scan poses: the recording's ground\n"
        "truth when it has it (simulated recordings), else the Hector mapper's estimate.\n"
        "Unknown map cells stay unknown (255) in the master: without --options the costmap tracks\n"
        "unknown space (track_unknown_space: true, as Nav2's global costmap); with --options the\n"
        "file decides, as in costmap_2d (track_unknown_space false: the obstacle layer's free cells\n"
        "overwrite the static layer's unknown ones, and a warning says so).\n");
    if (!a.help()) throw UsageError(!a.has("map") ? "--map is required" : "--out is required");
    return 0;
  }
  costmap::CostmapParams params;
  if (a.has("options")) {
    auto p = costmap::loadCostmapParams(a.get("options"), a.get("section"));
    if (!p) {
      std::fprintf(stderr, "lidarmap-cli costmap: %s\n", p.error().c_str());
      return 1;
    }
    for (const auto& w : p->warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    params = p->params;
  } else {
    if (a.has("lab-robot")) params = costmap::labRobotCostmapParams();
    // A whole-map costmap of a map keeps its unknown space, as the static layer's default
    // (track_unknown_space true) means and Nav2's global costmap is configured.
    params.costmap.track_unknown_space = params.static_layer.track_unknown_space;
  }
  if (params.static_layer.track_unknown_space &&
      !params.obstacle_layer.track_unknown_space.value_or(params.costmap.track_unknown_space) &&
      std::find(params.plugins.begin(), params.plugins.end(), costmap::LayerKind::kObstacle) !=
          params.plugins.end()) {
    std::fprintf(stderr,
                 "warning: track_unknown_space is false for the obstacle layer: as in costmap_2d, "
                 "its free cells overwrite the map's unknown cells in the master (set "
                 "track_unknown_space: true to keep them)\n");
  }
  params.costmap.rolling_window = false;  // a whole-map costmap
  if (auto v = costmap::validate(params); !v) throw UsageError(v.error());
  auto map = io::loadMap(a.get("map"));
  if (!map) {
    std::fprintf(stderr, "lidarmap-cli costmap: %s\n", map.error().c_str());
    return 1;
  }
  for (const auto& w : map->warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  auto layered = costmap::buildLayeredCostmap(params);
  auto* st = dynamic_cast<costmap::StaticLayer*>(layered->layer("static"));
  if (!st) {
    std::fprintf(stderr, "lidarmap-cli costmap: the parameters have no static layer to hold %s\n", a.get("map").c_str());
    return 1;
  }
  if (auto s = st->setMap(map->map); !s) {
    std::fprintf(stderr, "lidarmap-cli costmap: %s\n", s.error().c_str());
    return 1;
  }
  Pose2D robot{map->map.origin_x + map->map.width * map->map.resolution / 2,
               map->map.origin_y + map->map.height * map->map.resolution / 2, 0.0};
  std::size_t scans = 0;
  layered->updateMap(robot.x, robot.y, robot.theta);
  if (a.has("input")) {
    auto* obs = dynamic_cast<costmap::ObstacleLayer*>(layered->layer("obstacle"));
    if (!obs) {
      std::fprintf(stderr, "lidarmap-cli costmap: --input needs an obstacle layer in the parameters\n");
      return 1;
    }
    io::OpenOptions oo;
    oo.scan_topic = a.get("topic");
    auto rec = io::openRecording(a.get("input"), oo);
    if (!rec) {
      std::fprintf(stderr, "lidarmap-cli costmap: %s\n", rec.error().c_str());
      return 1;
    }
    slam::HectorMapper mapper;
    for (const auto& s : rec->scans) {
      const Pose2D p = s.truth ? *s.truth : mapper.process(s.scan, s.odometry);
      obs->addScan(s.scan, p);
      robot = p;
      // The costmap follows the scans as a navigation stack's would, a few times a second.
      if (++scans % 10 == 0) layered->updateMap(robot.x, robot.y, robot.theta);
    }
    layered->updateMap(robot.x, robot.y, robot.theta);
  }
  std::error_code ec;
  std::filesystem::create_directories(a.get("out"), ec);
  if (auto s = costmap::exportCostmapLayers(*layered, a.get("out")); !s) {
    std::fprintf(stderr, "lidarmap-cli costmap: %s\n", s.error().c_str());
    return 1;
  }
  const auto& m = layered->costmap();
  std::size_t lethal = 0, inscribed = 0, unknown = 0;
  for (int j = 0; j < m.sizeY(); ++j) {
    for (int i = 0; i < m.sizeX(); ++i) {
      const uint8_t c = m.getCost(i, j);
      lethal += c == 254, inscribed += c == 253, unknown += c == 255;
    }
  }
  std::printf("costmap %dx%d at %g m: %zu lethal, %zu inscribed, %zu unknown cells; %zu scans; written to %s\n",
              m.sizeX(), m.sizeY(), m.resolution(), lethal, inscribed, unknown, scans, a.get("out").c_str());
  for (const auto& w : layered->warnings()) std::fprintf(stderr, "warning: %s\n", w.c_str());
  return 0;
}

}  // namespace lidarmap::cli
