#pragma once

#include <QPointF>
#include <QString>
#include <QWidget>
#include <cstdint>

#include "scan/laser_scan.h"

namespace lidarmap::widgets {

// Draws one laser scan in the robot frame, the way a scanner's configuration tool does: the
// robot at the centre pointing up (x forward = screen up, y left = screen left), the valid points,
// range rings every metre, the device's valid band (range_min..range_max) shaded inside its field
// of view, and the field-of-view boundaries.
//
// Interaction: the wheel zooms about the cursor, a drag pans, a double click fits. Until the user
// zooms or pans, the view fits itself to the data (with hysteresis, so it does not breathe with
// every scan). It repaints only when a scan arrives, the view changes or the cursor moves.
// It holds a copy of the scan it shows; it never opens a socket or a file.
class ScanView : public QWidget {
  Q_OBJECT

 public:
  explicit ScanView(QWidget* parent = nullptr);

  // Shows `scan` and schedules one repaint.
  void setScan(const LaserScan& scan);
  void clearScan();
  bool hasScan() const { return has_scan_; }
  const LaserScan& scan() const { return scan_; }
  uint64_t scansReceived() const { return scans_received_; }  // setScan() calls so far

  // A stale scan (the source stopped) is drawn dimmed with `reason` shown over it.
  void setStale(bool stale, const QString& reason = {});
  bool isStale() const { return stale_; }
  // Shown while there is no scan.
  void setPlaceholderText(const QString& text);

  void setShowRangeRings(bool on);
  void setShowFieldOfView(bool on);
  void setShowValidBand(bool on);
  void setShowContour(bool on);  // thin lines joining neighbouring beams on the same surface
  bool showRangeRings() const { return show_rings_; }
  bool showFieldOfView() const { return show_fov_; }
  bool showValidBand() const { return show_band_; }
  bool showContour() const { return show_contour_; }

  double pixelsPerMetre() const { return scale_; }
  bool autoFit() const { return auto_fit_; }
  // Robot frame (m) <-> widget pixels.
  QPointF toWidget(double x, double y) const;
  QPointF toRobot(const QPointF& widget_pos) const;

  QSize sizeHint() const override { return {900, 700}; }
  QSize minimumSizeHint() const override { return {240, 200}; }

 public slots:
  // Fits the scan (or the valid band when there is none) with the robot at the centre, and
  // keeps fitting as new scans come until the user zooms or pans.
  void fit();
  void zoomIn();
  void zoomOut();

 signals:
  // The cursor's position in the robot frame (m); emitted while hovering.
  void cursorMoved(QPointF robot_xy);
  void viewChanged();

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  double fitScale() const;  // px/m that shows all valid points with the robot at the centre
  void applyFit(double scale);
  void zoomAbout(const QPointF& widget_pos, double factor);
  void userTookOver();
  // Field of view in robot angles (rad): the scan's, or the LMS100's -135..+135 deg.
  void fieldOfView(double& from, double& to) const;
  double rangeMin() const;
  double rangeMax() const;

  void paintBackground(QPainter& p) const;
  void paintValidBand(QPainter& p) const;
  void paintRings(QPainter& p) const;
  void paintFieldOfView(QPainter& p) const;
  void paintScan(QPainter& p) const;
  void paintRobot(QPainter& p) const;
  void paintOverlay(QPainter& p) const;

  LaserScan scan_;
  bool has_scan_ = false;
  uint64_t scans_received_ = 0;
  bool stale_ = false;
  QString stale_reason_;
  QString placeholder_;

  bool show_rings_ = true;
  bool show_fov_ = true;
  bool show_band_ = true;
  bool show_contour_ = true;

  double scale_ = 20.0;  // pixels per metre
  QPointF pan_;          // widget offset of the robot from the widget's centre, px
  bool auto_fit_ = true;
  bool fitted_ = false;  // a fit has been applied since the last scan was cleared

  bool dragging_ = false;
  QPointF drag_last_;
  bool hovering_ = false;
  QPointF hover_pos_;
};

}  // namespace lidarmap::widgets
