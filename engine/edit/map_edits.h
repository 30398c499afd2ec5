#pragma once

// The edits an operator makes to a SLAM map before handing it to a navigation stack, as a layer
// over the raw map: an ordered list of operations, each in the map frame that the operations
// before it left (a rotation or a new origin changes the frame of everything after it), with an
// undo / redo history. The raw map is never changed: applyEdits (apply_edits.h) computes the
// edited map from it, so the same list re-applies to a new map of the same place (after
// re-mapping), where its operations still fall on the map.
//
// Units: metres and radians, map frame (x right, y up).

#include <cstdint>
#include <string>
#include <vector>

#include "measure/measurement.h"

namespace lidarmap::edit {

using measure::MapPoint;

enum class EditKind {
  kPaintPolygon,  // cells inside `points` (>= 3, closed) and on its outline take `value`
  kPaintLine,     // cells the polyline `points` (>= 2) passes through take `value`
  kFill,          // the 4-connected region of cells of the same class (free / unknown /
                  // occupied) as the cell under points[0] takes `value`
  kCrop,          // only the cells whose centres lie in the rectangle points[0]..points[1] stay
  kRotate,        // the map turns by `angle` about the frame origin (so a wall becomes level)
  kSetOrigin,     // points[0] becomes the frame origin (0, 0)
  kKeepoutZone,   // a keepout zone: polygon `points` (>= 3)
  kSpeedZone,     // a speed-limit zone: polygon `points` (>= 3) with limit `speed`
};

// "paint_polygon", "paint_line", "fill", "crop", "rotate", "set_origin", "keepout_zone",
// "speed_zone"; parseEditKind returns false for anything else.
const char* editKindName(EditKind kind);
bool parseEditKind(const std::string& text, EditKind* kind);
// Whether the kind changes the frame (rotate, set_origin).
bool changesFrame(EditKind kind);
// Whether the kind is a navigation zone (keepout, speed).
bool isZone(EditKind kind);

// How the speed zones' limits are meant (Nav2's CostmapFilterInfo type 1 and 2).
enum class SpeedLimitType { kPercent = 1, kAbsolute = 2 };

struct MapEdit {
  EditKind kind = EditKind::kPaintPolygon;
  std::vector<MapPoint> points;  // m, in the frame the edits before this one leave
  int8_t value = 0;              // paint, fill: -1 unknown, 0 free, 100 occupied
  double angle = 0.0;            // rotate: rad, counter-clockwise
  double speed = 0.0;            // speed zone: percent of the robot's maximum (0 < s <= 100)
                                 // or m/s (> 0), as the document's SpeedLimitType says
};

// The angle that turns the wall from a to b level (along x): in (-pi/2, pi/2].
double levellingAngle(const MapPoint& a, const MapPoint& b);

// Checks the point count, finite coordinates, the paint value (-1, 0 or 100), a non-degenerate
// crop rectangle and the speed limit for `type`. The message says what is wrong.
Status validate(const MapEdit& edit, SpeedLimitType type = SpeedLimitType::kPercent);

// The list of edits with its history: edits() are the ones in force; undo() takes the last one
// back, redo() puts it back, and push() after an undo forgets what could have been redone.
class MapEdits {
 public:
  const std::vector<MapEdit>& edits() const { return edits_; }
  bool empty() const { return edits_.empty(); }
  std::size_t size() const { return edits_.size(); }

  // Appends `edit` (checked with validate(); fails changing nothing).
  Status push(const MapEdit& edit);
  bool canUndo() const { return !edits_.empty(); }
  bool canRedo() const { return !redo_.empty(); }
  bool undo();
  bool redo();
  // Keeps the first `n` edits, forgetting the history (the GUI's undo stack drives it this way).
  void truncate(std::size_t n);
  void clear();

  SpeedLimitType speedLimitType() const { return speed_type_; }
  void setSpeedLimitType(SpeedLimitType type) { speed_type_ = type; }

  bool operator==(const MapEdits& o) const;

 private:
  std::vector<MapEdit> edits_;
  std::vector<MapEdit> redo_;  // most recently undone last
  SpeedLimitType speed_type_ = SpeedLimitType::kPercent;
};

bool operator==(const MapEdit& a, const MapEdit& b);

}  // namespace lidarmap::edit
