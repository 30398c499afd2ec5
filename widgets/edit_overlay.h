#pragma once

#include <QImage>
#include <QMetaType>
#include <QObject>
#include <QPointF>
#include <memory>
#include <vector>

#include "edit/apply_edits.h"
#include "edit/map_edits.h"

class QPainter;

namespace lidarmap::widgets {

class MapView;

// The map editing tools of a MapView.
enum class EditTool {
  kNone,
  kErase,       // two clicks: the corners of a rectangle painted with the paint value
  kPolygon,     // clicks, then Enter / right click / double click: a polygon of the paint value
  kWallLine,    // clicks, then Enter: an occupied polyline
  kFill,        // one click: flood fill with the paint value
  kCrop,        // two clicks: the corners of the rectangle to keep
  kStraighten,  // two clicks along a wall: the map turns so that it is level
  kOrigin,      // one click: the new origin
  kKeepout,     // clicks, then Enter: a keepout zone
  kSpeed,       // clicks, then Enter: a speed zone with the speed limit
};

// Draws the edited-cells layer and the navigation zones of the current EditedMap (edited frame,
// as the view's map), and turns clicks into edit::MapEdit values (points snapped to walls as
// the measuring tool snaps them), announced with editFinished; it keeps no edit list (the
// window does, with undo). GUI thread.
class EditOverlay : public QObject {
  Q_OBJECT

 public:
  explicit EditOverlay(MapView* view);

  EditTool tool() const { return tool_; }
  bool active() const { return tool_ != EditTool::kNone; }
  int8_t paintValue() const { return paint_value_; }
  double speedLimit() const { return speed_; }
  const std::vector<edit::MapPoint>& pendingPoints() const { return pending_; }
  const std::shared_ptr<const edit::EditedMap>& edited() const { return edited_; }
  bool showEditedCells() const { return show_edited_; }

  // Map view hooks: return true when the event was the tool's.
  bool click(const QPointF& widget_pos);
  bool finish();
  bool cancel();
  void hover(const QPointF& widget_pos, bool inside);
  void paint(QPainter& p);

 public slots:
  void setTool(lidarmap::widgets::EditTool tool);
  void setPaintValue(int value);  // -1, 0, 100
  void setSpeedLimit(double speed);
  void setEdited(std::shared_ptr<const lidarmap::edit::EditedMap> edited);
  void setShowEditedCells(bool on);

 signals:
  void toolChanged(lidarmap::widgets::EditTool tool);
  void editFinished(const lidarmap::edit::MapEdit& edit);

 private:
  std::size_t pointsToFinish() const;  // 0: finished by finish()
  void emitEdit();
  void paintEditedCells(QPainter& p);

  MapView* view_;
  EditTool tool_ = EditTool::kNone;
  int8_t paint_value_ = 0;
  double speed_ = 50.0;
  std::vector<edit::MapPoint> pending_;
  std::shared_ptr<const edit::EditedMap> edited_;
  std::shared_ptr<const edit::EditedMap> imaged_;  // what cells_image_ shows
  QImage cells_image_;
  bool show_edited_ = true;
  bool hovering_ = false;
  QPointF hover_;
};

}  // namespace lidarmap::widgets

Q_DECLARE_METATYPE(lidarmap::edit::MapEdit)
