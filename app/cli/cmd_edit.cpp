// lidarmap-cli edit: a map edit file applied to a map_server map, written as the navigation set
// (the edited map, the Nav2 keepout and speed masks and their filter parameters) and, on request,
// the costmap of the edited map with its keepout zones lethal.
#include <cstdio>
#include <filesystem>

#include "cli_args.h"
#include "commands.h"
#include "costmap/costmap_file.h"
#include "costmap/costmap_params.h"
#include "edit/apply_edits.h"
#include "edit/edit_file.h"
#include "edit/nav_masks.h"
#include "io/map_file.h"
#include "session/costmap_export.h"

namespace lidarmap::cli {

int runEdit(const std::vector<std::string>& argv) {
  Args a(argv, {"map", "edits", "out", "costmap", "options", "section"}, {});
  if (a.help() || !a.has("map") || !a.has("edits") || !a.has("out")) {
    std::printf(
        "usage: lidarmap-cli edit --map MAP.yaml --edits EDITS.yaml --out OUT.yaml\n"
        "                         [--costmap DIR [--options COSTMAP_PARAMS.yaml] [--section S]]\n"
        "Applies a map edit file (what the window's File > Save Map Edits writes: erase, lines,\n"
        "polygons, fill, crop, rotate, origin, keepout and speed zones) to a map_server map and writes\n"
        "the navigation set: OUT.yaml + image (the edited map, trinary), OUT_keepout_mask.yaml + .pgm,\n"
        "OUT_speed_mask.yaml + .pgm (raw) and OUT_keepout_filter.yaml / OUT_speed_filter.yaml (Nav2's\n"
        "filter mask server and costmap filter info server parameters). The masks have the map's\n"
        "size, resolution and origin. --costmap DIR also writes the costmap layers of the edited map\n"
        "with the keepout zones lethal (as lidarmap-cli costmap, without scans).\n");
    if (!a.help()) {
      throw UsageError(!a.has("map") ? "--map is required"
                                     : !a.has("edits") ? "--edits is required" : "--out is required");
    }
    return 0;
  }
  auto map = io::loadMap(a.get("map"));
  if (!map) {
    std::fprintf(stderr, "lidarmap-cli edit: %s\n", map.error().c_str());
    return 1;
  }
  for (const auto& w : map->warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  auto edits = edit::loadEdits(a.get("edits"));
  if (!edits) {
    std::fprintf(stderr, "lidarmap-cli edit: %s\n", edits.error().c_str());
    return 1;
  }
  auto edited = edit::applyEdits(map->map, *edits);
  if (!edited) {
    std::fprintf(stderr, "lidarmap-cli edit: %s\n", edited.error().c_str());
    return 1;
  }
  for (const auto& w : edited->warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  auto paths = edit::exportNavigationSet(*edited, a.get("out"));
  if (!paths) {
    std::fprintf(stderr, "lidarmap-cli edit: %s\n", paths.error().c_str());
    return 1;
  }
  std::size_t keepout = 0, speed = 0;
  for (const auto& z : edited->zones) (z.kind == edit::EditKind::kKeepoutZone ? keepout : speed)++;
  std::printf("edited %zu edits: %dx%d cells at %g m, origin (%g, %g), %zu cells edited, %zu keepout "
              "and %zu speed zones; wrote %s, %s, %s, %s, %s\n",
              edits->size(), edited->map.width, edited->map.height, edited->map.resolution,
              edited->map.origin_x, edited->map.origin_y, edited->edited_cells, keepout, speed,
              paths->map.c_str(), paths->keepout_mask.c_str(), paths->speed_mask.c_str(),
              paths->keepout_params.c_str(), paths->speed_params.c_str());
  if (a.has("costmap")) {
    costmap::CostmapParams params;
    if (a.has("options")) {
      auto p = costmap::loadCostmapParams(a.get("options"), a.get("section"));
      if (!p) {
        std::fprintf(stderr, "lidarmap-cli edit: %s\n", p.error().c_str());
        return 1;
      }
      params = p->params;
    } else {
      params.costmap.track_unknown_space = params.static_layer.track_unknown_space;
    }
    params.costmap.rolling_window = false;
    auto images = session::costmapForStaticMap(
        params, costmap::trinaryMap(edit::withKeepoutOccupied(*edited)));
    if (!images) {
      std::fprintf(stderr, "lidarmap-cli edit: %s\n", images.error().c_str());
      return 1;
    }
    if (auto s = session::exportCostmapImages(**images, a.get("costmap")); !s) {
      std::fprintf(stderr, "lidarmap-cli edit: %s\n", s.error().c_str());
      return 1;
    }
    std::printf("costmap of the edited map written to %s\n", a.get("costmap").c_str());
  }
  return 0;
}

}  // namespace lidarmap::cli
