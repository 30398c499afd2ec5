#pragma once

// The edited map: a raw map with a MapEdits list applied, the cells the edits touched, the
// navigation zones in the edited map's frame and the transform from the raw map's frame to it.

#include <cstdint>
#include <string>
#include <vector>

#include "edit/map_edits.h"
#include "geometry/pose2d.h"
#include "io/map_file.h"

namespace lidarmap::edit {

// A keepout or speed zone in the edited map's frame.
struct Zone {
  EditKind kind = EditKind::kKeepoutZone;
  std::vector<MapPoint> polygon;  // m
  double speed = 0.0;             // speed zones: the limit (percent or m/s)
};

struct EditedMap {
  io::OccupancyMap map;  // the edited map (origin yaw 0; same values as the raw map elsewhere)
  // One per cell of `map`: 1 where an edit painted or filled the cell, else 0.
  std::vector<uint8_t> edited;
  std::size_t edited_cells = 0;
  std::vector<Zone> zones;
  // Raw map frame -> edited map frame: p_edited = frame.transformPoint(p_raw), and a pose
  // becomes frame.compose(pose). Identity without rotate / set_origin edits.
  Pose2D frame;
  SpeedLimitType speed_type = SpeedLimitType::kPercent;
  // Edits that fell off the map (no cell under them: "edit 3 (paint_polygon) is outside the
  // map"), e.g. after re-mapping a smaller area; they are skipped.
  std::vector<std::string> warnings;
};

// Applies `edits` in order to `raw` (values -1, 0..100; a rotated origin is not supported).
//   paint polygon: the cells whose centres lie inside the polygon (even-odd rule) and the cells
//     its outline passes through; paint line: the cells the polyline passes through, 4-connected
//     (so a drawn wall has no diagonal gap); fill: 4-connected flood fill of the seed cell's
//     class (unknown -1; free 0..24; occupied >= 65; the rest each its own value);
//   crop: keeps the cells whose centres lie in the rectangle;
//   rotate: resamples the map turned by the angle about the frame origin onto a new grid of the
//     same resolution covering its turned known (or edited) cells and 5 cells around them
//     (nearest cell; a cell takes the highest occupancy
//     of the raw cells under its centre and four points a quarter cell around it, so that thin
//     walls stay closed); unknown outside the raw map;
//   set origin: shifts the frame so that the point is (0, 0); the cells do not move.
// Zones are carried to the final frame through later rotate / set_origin edits.
// Fails only for a raw map that is empty or rotated.
Result<EditedMap> applyEdits(const io::OccupancyMap& raw, const MapEdits& edits);

// The edited map with every cell of a keepout zone occupied (100): what the costmap's static
// layer takes, so that keepout shows lethal.
io::OccupancyMap withKeepoutOccupied(const EditedMap& edited);

// The cells of `map` whose centres lie inside `polygon` or on its outline (indices into
// map.data).
std::vector<std::size_t> polygonCells(const io::OccupancyMap& map,
                                      const std::vector<MapPoint>& polygon);

}  // namespace lidarmap::edit
