#pragma once

#include <QPointF>
#include <QSizeF>
#include <Qt>

namespace lidarmap::widgets {

// The pan and zoom shared by the 2-D views (MapView, ScanView): a uniform scale and the point
// of the view plane shown at the widget's centre, the "fit until the user takes over" flag and
// a drag in progress. The view plane is in metres with u to the right and v up; each view maps
// its own frame onto it (the map's world frame as is, the scan's robot frame turned so that
// forward is up). Widget positions are px with y down. Not a QObject: the view that owns it
// repaints and emits its own signals.
class ViewTransform {
 public:
  static constexpr double kWheelStep = 1.2;  // zoom factor per wheel notch

  // Scales are px/m; `min_scale` <= `max_scale`.
  ViewTransform(double min_scale, double max_scale, double scale = 20.0);

  double scale() const { return scale_; }
  QPointF centre() const { return centre_; }  // view-plane point at the widget's centre, m
  double minScale() const { return min_scale_; }
  double maxScale() const { return max_scale_; }
  double clampScale(double scale) const;

  QPointF toWidget(const QPointF& plane, const QSizeF& viewport) const;
  QPointF toPlane(const QPointF& widget_pos, const QSizeF& viewport) const;

  // Multiplies the scale by `factor` (clamped) keeping the plane point under `widget_pos` where
  // it is. Returns false, and changes nothing, when the clamped scale stays the same; otherwise
  // the user has taken over (auto fit ends).
  bool zoomAbout(const QPointF& widget_pos, double factor, const QSizeF& viewport);
  // The zoom factor of a wheel turn of `angle_delta` eighths of a degree (120 a notch).
  static double wheelFactor(int angle_delta);
  // Moves the content by `delta` px; the user has taken over.
  void panBy(const QPointF& delta);
  // Shows `centre` at the widget's centre at `scale` (clamped); leaves auto fit as it is.
  void setView(double scale, const QPointF& centre);
  // The scale (clamped) at which `extent` (m) fills `room` (px) in both directions.
  double fitScale(const QSizeF& extent, const QSizeF& room) const;

  // Whether the view fits itself to its content (until the user zooms or pans).
  bool autoFit() const { return auto_fit_; }
  void setAutoFit(bool on) { auto_fit_ = on; }

  // A drag with the left or middle button pans.
  static bool isPanButton(Qt::MouseButton button) {
    return button == Qt::LeftButton || button == Qt::MiddleButton;
  }
  bool dragging() const { return dragging_; }
  void beginDrag(const QPointF& widget_pos);
  // Pans by the move since the last position; returns whether it moved.
  bool dragTo(const QPointF& widget_pos);
  // Returns whether a drag was in progress.
  bool endDrag();

  // A "nice" length (1, 2 or 5 times a power of ten metres) at least `min_px` long on screen.
  double niceLength(double min_px) const { return niceStep(min_px / scale_); }
  static double niceStep(double min_value);

 private:
  double min_scale_;
  double max_scale_;
  double scale_;    // px/m
  QPointF centre_;  // m
  bool auto_fit_ = true;
  bool dragging_ = false;
  QPointF drag_last_;  // px
};

}  // namespace lidarmap::widgets
