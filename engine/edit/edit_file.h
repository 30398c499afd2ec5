#pragma once

// Map edits as a YAML file (what the window saves beside a map and `lidarmap-cli edit` applies):
//
//   speed_limit_type: percent        # or absolute (m/s)
//   edits:
//     - {kind: paint_polygon, value: 0, points: [[1.0, 2.0], [1.5, 2.0], [1.5, 2.5]]}
//     - {kind: rotate, angle: 0.0123}
//     - {kind: speed_zone, speed: 30, points: [[...], ...]}
//
// Kinds and fields as MapEdit (map_edits.h): value for paint_polygon / paint_line / fill, angle
// for rotate, speed for speed_zone, points for the others. Loading is strict: an unknown key,
// a missing field or an edit validate() rejects is an error naming the edit.

#include <string>

#include "common/result.h"
#include "edit/map_edits.h"

namespace lidarmap::edit {

std::string formatEdits(const MapEdits& edits);
Result<MapEdits> parseEdits(const std::string& yaml_text);

// Where the edits of map DIR/NAME.yaml go: DIR/NAME.edits.yaml.
std::string editsPathFor(const std::string& map_yaml);

// Written under a temporary name and renamed into place.
Status saveEdits(const MapEdits& edits, const std::string& path);
Result<MapEdits> loadEdits(const std::string& path);

}  // namespace lidarmap::edit
