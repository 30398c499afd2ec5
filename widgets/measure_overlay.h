#pragma once

#include <QMetaType>
#include <QObject>
#include <QPointF>
#include <QString>
#include <vector>

#include "measure/measurement.h"
#include "measure/wall_snap.h"

class QPainter;

namespace lidarmap::widgets {

class MapView;

enum class MeasureTool { kNone, kDistance, kPolyline, kAngle };

// A finished measurement as the map shows it; the label is made by whoever owns the list.
struct ShownMeasurement {
  int id = 0;
  measure::Measurement measurement;
  QString label;  // e.g. "7.950 m ± 0.072 m"
  bool selected = false;
};

// The measuring tool of a MapView: the tool mode, the points of the measurement being made
// (each click adds one, snapped to the nearest wall cell when snapping is on), the finished
// measurements drawn with their labels, and the rubber band to the cursor with its live value.
// Distance finishes at its second point and angle at its third (the vertex is the second
// click); a polyline finishes with Enter, a double click or a right click. Esc drops the points
// of the measurement being made, or leaves the tool when there are none.
//
// It owns no measurement list: finished measurements are announced with measurementFinished and
// come back through setMeasurements (the Measurements dock keeps them, with undo). GUI thread.
class MeasureOverlay : public QObject {
  Q_OBJECT

 public:
  explicit MeasureOverlay(MapView* view);

  MeasureTool tool() const { return tool_; }
  bool active() const { return tool_ != MeasureTool::kNone; }
  bool snapToWalls() const { return snap_; }
  const measure::SnapOptions& snapOptions() const { return snap_options_; }
  void setSnapOptions(const measure::SnapOptions& options) { snap_options_ = options; }
  const std::vector<measure::MapPoint>& pendingPoints() const { return pending_; }
  const std::vector<ShownMeasurement>& measurements() const { return shown_; }

  // The uncertainty model for the view's map (its resolution; 5 cm without a map).
  measure::UncertaintyModel model() const;
  // Where a click at `widget_pos` puts a point: on the nearest wall cell when snapping is on and
  // one is near, else under the cursor. `snapped` (may be null) tells which.
  measure::MapPoint pointAt(const QPointF& widget_pos, bool* snapped = nullptr) const;
  // "7.950 m ± 0.072 m", "90.0° ± 1.2°" (U = k sigma).
  static QString formatValue(measure::MeasurementKind kind, const measure::MeasuredValue& v);

  // Map view hooks: return true when the event was the tool's.
  bool click(const QPointF& widget_pos);
  bool finish();  // a polyline with >= 2 points; false otherwise
  bool cancel();  // Esc
  void hover(const QPointF& widget_pos, bool inside);
  void paint(QPainter& p) const;

 public slots:
  void setTool(lidarmap::widgets::MeasureTool tool);
  void setSnapToWalls(bool on);
  void setMeasurements(const std::vector<lidarmap::widgets::ShownMeasurement>& shown);

 signals:
  void toolChanged(lidarmap::widgets::MeasureTool tool);
  void measurementFinished(const lidarmap::measure::Measurement& measurement);

 private:
  measure::MeasurementKind kind() const;
  void emitFinished();

  MapView* view_;
  MeasureTool tool_ = MeasureTool::kNone;
  bool snap_ = true;
  measure::SnapOptions snap_options_;
  std::vector<measure::MapPoint> pending_;
  std::vector<ShownMeasurement> shown_;
  bool hovering_ = false;
  QPointF hover_;  // widget pixels
};

}  // namespace lidarmap::widgets

Q_DECLARE_METATYPE(lidarmap::measure::Measurement)
