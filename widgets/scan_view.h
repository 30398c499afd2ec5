#pragma once

#include <QLineF>
#include <QPointF>
#include <QString>
#include <QVector>
#include <QWidget>
#include <array>
#include <cstdint>

#include "scan/laser_scan.h"
#include "view_transform.h"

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
//
// Raw or filtered: it can be given the scan as the source delivered it and the same scan as the
// mapper got it (after the software range gate and mean filter), and shows either. The filtered
// view draws the beams the filters removed (a return in the raw scan, none in the filtered one) as
// hollow red rings where the raw scan had them, shades the filtered scan's band (the gate's), and
// its read-out reports the filtered values. Raw is the default: the dock is the sensor's live
// view (the Sensor and Quality docks read the same raw data), and the filtered scan is missing
// when mapping is off and arrives at rate/N with the device-mode mean filter.
class ScanView : public QWidget {
  Q_OBJECT

 public:
  // How the scan's points are coloured.
  enum class ColourMode {
    Plain,  // one colour
    Range,  // a perceptual ramp (dark blue -> yellow) over the valid band, range_min..range_max
    Rssi,   // an intensity ramp over 0..the scan's highest RSSI; plain when there is none
  };

  // What the cursor is over, computed from the current scan on each mouse move (no allocation).
  // The beam is the one nearest the cursor's bearing, within half an angular step; outside the
  // field of view there is none. D_min uses r1 = r2 = r: D_min = 2·r·sin(α/2), α = the scan's
  // angular increment (detect::minDetectableSizeAtRange).
  struct HoverReadout {
    bool active = false;    // the cursor is over the widget
    double cursor_x = 0.0;  // cursor, robot frame, m
    double cursor_y = 0.0;
    double cursor_range = 0.0;        // m
    double cursor_bearing_deg = 0.0;  // robot frame
    double cursor_dmin_mm = 0.0;      // D_min at the cursor's own range (0 without a scan)
    bool on_beam = false;             // a beam lies within half a step of the cursor's bearing
    int beam = -1;                    // its index
    double angle_deg = 0.0;           // its angle, robot frame
    bool has_return = false;          // its range is valid (inside the band)
    double range = 0.0;               // m, its measured range (when has_return)
    double x = 0.0;                   // its hit point, robot frame, m (when has_return)
    double y = 0.0;
    bool has_rssi = false;
    double rssi = 0.0;
    double dmin_mm = 0.0;  // D_min at the beam's range (when has_return)
    bool filtered = false;  // read from the filtered scan
    bool removed = false;   // the filters removed this beam's return (filtered only)
    double raw_range = 0.0;  // m, the raw scan's reading of a removed beam
  };

  // Which scan is shown.
  enum class ScanKind {
    Raw,       // as the source delivered it
    Filtered,  // as the mapper got it; the raw one while there is none
  };

  explicit ScanView(QWidget* parent = nullptr);

  // Shows `scan` (raw, with no filtered scan) and schedules one repaint.
  void setScan(const LaserScan& scan);
  // The raw scan and the one the mapper got from it (nullptr: none, e.g. mapping is off);
  // schedules one repaint.
  void setScans(const LaserScan& raw, const LaserScan* filtered);
  void clearScan();
  bool hasScan() const { return has_scan_; }
  const LaserScan& scan() const { return scan_; }  // the raw scan
  bool hasFilteredScan() const { return has_filtered_; }

  void setScanKind(ScanKind kind);
  ScanKind scanKind() const { return scan_kind_; }
  // The filtered scan is shown (Filtered chosen and there is one).
  bool showsFiltered() const { return scan_kind_ == ScanKind::Filtered && has_filtered_; }
  // The scan drawn and read out: the filtered one when showsFiltered(), else the raw one.
  const LaserScan& shownScan() const { return showsFiltered() ? filtered_ : scan_; }
  // Beams with a return in the raw scan and none in the filtered one (0 without a filtered scan
  // of the same size).
  std::size_t removedBeams() const { return removed_; }
  // Points drawn as the shown scan's returns (its valid beams).
  std::size_t drawnPoints() const { return shownScan().validCount(); }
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

  void setColourMode(ColourMode mode);
  ColourMode colourMode() const { return colour_mode_; }
  // RSSI colouring was asked for but the scan carries no intensities: drawn plain, and the
  // legend says so.
  bool rssiFallback() const;
  const HoverReadout& hoverReadout() const { return hover_; }

  double pixelsPerMetre() const { return view_.scale(); }
  bool autoFit() const { return view_.autoFit(); }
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
  bool event(QEvent* event) override;  // the read-out's tooltip (the D_min formula)

 private:
  double fitScale() const;  // px/m that shows all valid points with the robot at the centre
  void applyFit(double scale);
  void zoomAbout(const QPointF& widget_pos, double factor);
  // Field of view in robot angles (rad): the scan's, or the LMS100's -135..+135 deg.
  void fieldOfView(double& from, double& to) const;
  // The shown scan's valid band (the gate's when filtered).
  double rangeMin() const;
  double rangeMax() const;
  double rawRangeMax() const;  // the raw scan's: rings, axes and field of view reach it
  bool isRemoved(std::size_t i) const;

  void paintBackground(QPainter& p) const;
  void paintValidBand(QPainter& p) const;
  void paintRings(QPainter& p) const;
  void paintFieldOfView(QPainter& p) const;
  void paintScan(QPainter& p) const;
  void paintRobot(QPainter& p) const;
  void paintOverlay(QPainter& p) const;
  // Top right below `top`; below `avoid` (the info panel) when it would overlap it.
  void paintLegend(QPainter& p, double top, const QRectF& avoid) const;
  void paintHover(QPainter& p) const;
  void updateHover();

  LaserScan scan_;
  bool has_scan_ = false;
  LaserScan filtered_;
  bool has_filtered_ = false;
  ScanKind scan_kind_ = ScanKind::Raw;
  std::size_t removed_ = 0;
  mutable QVector<QPointF> removed_points_;
  uint64_t scans_received_ = 0;
  bool stale_ = false;
  QString stale_reason_;
  QString placeholder_;

  bool show_rings_ = true;
  bool show_fov_ = true;
  bool show_band_ = true;
  bool show_contour_ = true;
  ColourMode colour_mode_ = ColourMode::Plain;
  HoverReadout hover_;
  // Paint buffers, kept between paints so a repaint (e.g. per mouse move) does not allocate.
  static constexpr int kColourBins = 48;  // points are drawn in this many colour groups
  mutable std::array<QVector<QPointF>, kColourBins> bins_;
  mutable QVector<QLineF> contour_;

  ViewTransform view_;   // view plane: u = -y (right), v = x (forward is up), robot at 0
  bool fitted_ = false;  // a fit has been applied since the last scan was cleared

  bool hovering_ = false;
  QPointF hover_pos_;
};

}  // namespace lidarmap::widgets
