#include "edit/map_edits.h"

#include <cmath>

namespace lidarmap::edit {

namespace {

struct KindName {
  EditKind kind;
  const char* name;
};
constexpr KindName kKindNames[] = {
    {EditKind::kPaintPolygon, "paint_polygon"}, {EditKind::kPaintLine, "paint_line"},
    {EditKind::kFill, "fill"},                  {EditKind::kCrop, "crop"},
    {EditKind::kRotate, "rotate"},              {EditKind::kSetOrigin, "set_origin"},
    {EditKind::kKeepoutZone, "keepout_zone"},   {EditKind::kSpeedZone, "speed_zone"},
};

}  // namespace

const char* editKindName(EditKind kind) {
  for (const KindName& k : kKindNames)
    if (k.kind == kind) return k.name;
  return "?";
}

bool parseEditKind(const std::string& text, EditKind* kind) {
  for (const KindName& k : kKindNames) {
    if (text == k.name) {
      *kind = k.kind;
      return true;
    }
  }
  return false;
}

bool changesFrame(EditKind kind) { return kind == EditKind::kRotate || kind == EditKind::kSetOrigin; }

bool isZone(EditKind kind) { return kind == EditKind::kKeepoutZone || kind == EditKind::kSpeedZone; }

double levellingAngle(const MapPoint& a, const MapPoint& b) {
  double angle = -std::atan2(b.y - a.y, b.x - a.x);
  // A wall has no direction: turn by the smaller of the two angles that level it.
  while (angle > M_PI / 2) angle -= M_PI;
  while (angle <= -M_PI / 2) angle += M_PI;
  return angle;
}

Status validate(const MapEdit& e, SpeedLimitType type) {
  const std::string name = editKindName(e.kind);
  std::size_t need = 0;
  switch (e.kind) {
    case EditKind::kPaintPolygon:
    case EditKind::kKeepoutZone:
    case EditKind::kSpeedZone:
      need = 3;
      break;
    case EditKind::kPaintLine:
    case EditKind::kCrop:
      need = 2;
      break;
    case EditKind::kFill:
    case EditKind::kSetOrigin:
      need = 1;
      break;
    case EditKind::kRotate:
      need = 0;
      break;
  }
  if (e.points.size() < need)
    return Status::failure(name + ": needs at least " + std::to_string(need) + " points");
  if (e.kind == EditKind::kCrop && e.points.size() != 2)
    return Status::failure("crop: needs exactly 2 points (opposite corners)");
  for (const MapPoint& p : e.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      return Status::failure(name + ": a point is not a finite number");
  }
  if ((e.kind == EditKind::kPaintPolygon || e.kind == EditKind::kPaintLine ||
       e.kind == EditKind::kFill) &&
      e.value != -1 && e.value != 0 && e.value != 100) {
    return Status::failure(name + ": value must be -1 (unknown), 0 (free) or 100 (occupied)");
  }
  if (e.kind == EditKind::kCrop &&
      (e.points[0].x == e.points[1].x || e.points[0].y == e.points[1].y)) {
    return Status::failure("crop: the rectangle has no area");
  }
  if (e.kind == EditKind::kRotate && !std::isfinite(e.angle))
    return Status::failure("rotate: angle is not a finite number");
  if (e.kind == EditKind::kSpeedZone) {
    if (type == SpeedLimitType::kPercent && !(e.speed > 0.0 && e.speed <= 100.0))
      return Status::failure("speed_zone: a limit in percent must be > 0 and <= 100");
    if (type == SpeedLimitType::kAbsolute && !(e.speed > 0.0 && std::isfinite(e.speed)))
      return Status::failure("speed_zone: a limit in m/s must be > 0");
  }
  return Status::success();
}

Status MapEdits::push(const MapEdit& edit) {
  if (Status s = validate(edit, speed_type_); !s) return s;
  edits_.push_back(edit);
  redo_.clear();
  return Status::success();
}

bool MapEdits::undo() {
  if (edits_.empty()) return false;
  redo_.push_back(edits_.back());
  edits_.pop_back();
  return true;
}

bool MapEdits::redo() {
  if (redo_.empty()) return false;
  edits_.push_back(redo_.back());
  redo_.pop_back();
  return true;
}

void MapEdits::truncate(std::size_t n) {
  if (n < edits_.size()) edits_.resize(n);
  redo_.clear();
}

void MapEdits::clear() {
  edits_.clear();
  redo_.clear();
}

bool operator==(const MapEdit& a, const MapEdit& b) {
  if (a.kind != b.kind || a.value != b.value || a.angle != b.angle || a.speed != b.speed ||
      a.points.size() != b.points.size()) {
    return false;
  }
  for (std::size_t k = 0; k < a.points.size(); ++k)
    if (a.points[k].x != b.points[k].x || a.points[k].y != b.points[k].y) return false;
  return true;
}

bool MapEdits::operator==(const MapEdits& o) const {
  return edits_ == o.edits_ && speed_type_ == o.speed_type_;
}

}  // namespace lidarmap::edit
