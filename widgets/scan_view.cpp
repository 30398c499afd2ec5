#include "scan_view.h"

#include <QFontMetricsF>
#include <QHelpEvent>
#include <QLineF>
#include <QLinearGradient>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QRadialGradient>
#include <QResizeEvent>
#include <QToolTip>
#include <QVector>
#include <QWheelEvent>
#include <algorithm>
#include <array>
#include <cmath>

#include "detect/min_detectable_size.h"
#include "scale_bar.h"

namespace lidarmap::widgets {

namespace {

// The LMS100's field of view in the robot frame: device -45..225 deg with 90 deg ahead.
constexpr double kDefaultFovFrom = -135.0 * M_PI / 180.0;
constexpr double kDefaultFovTo = 135.0 * M_PI / 180.0;
constexpr double kMinScale = 1.0;     // px/m: 20 m fits in 40 px
constexpr double kMaxScale = 8000.0;  // px/m: 1 mm is 8 px
constexpr double kFitMargin = 1.08;   // fit leaves 8 % around the data

// Palette of the view (dark, like an instrument display).
const QColor kBackgroundCentre(0x1d, 0x22, 0x2a);
const QColor kBackgroundEdge(0x12, 0x15, 0x1a);
const QColor kBand(0x4a, 0x8f, 0xd8, 26);
const QColor kBandEdge(0x4a, 0x8f, 0xd8, 90);
const QColor kRingMinor(0xff, 0xff, 0xff, 22);
const QColor kRingMajor(0xff, 0xff, 0xff, 52);
const QColor kRingLabel(0x9a, 0xa5, 0xb4);
const QColor kAxis(0xff, 0xff, 0xff, 34);
const QColor kFov(0xe0, 0xa8, 0x3c, 190);
const QColor kPoint(0x38, 0xe0, 0xa0);
const QColor kPointStale(0x80, 0x88, 0x94);
const QColor kText(0xd4, 0xda, 0xe3);
const QColor kTextDim(0x8d, 0x97, 0xa5);
const QColor kPanel(0x0b, 0x0d, 0x11, 190);

const QColor kHoverBeam(0xff, 0xff, 0xff, 200);
const QColor kHoverNoReturn(0xff, 0xff, 0xff, 90);
// Beams the filters removed (filtered view): hollow rings, red as the panels' errors.
const QColor kRemoved(0xe0, 0x6c, 0x5c, 200);

double deg(double rad) { return rad * 180.0 / M_PI; }

// Colour ramps, sampled at evenly spaced stops. Range: the upper three quarters of viridis
// (its darkest quarter vanishes on the dark background). RSSI: the upper part of inferno.
const std::array<QRgb, 5> kRangeRamp = {0x3b528b, 0x2c728e, 0x21918c, 0x5ec962, 0xfde725};
const std::array<QRgb, 5> kRssiRamp = {0x8a226a, 0xbc3754, 0xed6925, 0xfbb61a, 0xfcffa4};

QColor ramp(const std::array<QRgb, 5>& stops, double t) {
  t = std::clamp(t, 0.0, 1.0) * (stops.size() - 1);
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(t), stops.size() - 2);
  const double f = t - k;
  const QColor a(stops[k]), b(stops[k + 1]);
  return QColor::fromRgbF(a.redF() + f * (b.redF() - a.redF()),
                          a.greenF() + f * (b.greenF() - a.greenF()),
                          a.blueF() + f * (b.blueF() - a.blueF()));
}

QString signedDeg(double d) {
  // U+2212 minus sign reads better than a hyphen in figures.
  const QString v = QString::number(std::abs(d), 'f', std::abs(d - std::round(d)) < 0.05 ? 0 : 1);
  return (d < -0.05 ? QStringLiteral("\u2212") : (d > 0.05 ? QStringLiteral("+") : QString())) + v +
         QStringLiteral("\u00b0");
}

void drawPanel(QPainter& p, const QRectF& r) { paintPanel(p, r, kPanel); }

}  // namespace

ScanView::ScanView(QWidget* parent) : QWidget(parent), view_(kMinScale, kMaxScale) {
  setAttribute(Qt::WA_OpaquePaintEvent);
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  setCursor(Qt::CrossCursor);
  placeholder_ = tr("No scan yet \u2014 connect a source");
}

void ScanView::setScan(const LaserScan& scan) { setScans(scan, nullptr); }

void ScanView::setScans(const LaserScan& raw, const LaserScan* filtered) {
  scan_ = raw;
  has_scan_ = true;
  has_filtered_ = filtered != nullptr;
  filtered_ = filtered ? *filtered : LaserScan();
  removed_ = 0;
  if (has_filtered_ && filtered_.size() == scan_.size()) {
    for (std::size_t i = 0; i < scan_.size(); ++i) removed_ += isRemoved(i) ? 1 : 0;
  }
  ++scans_received_;
  if (view_.autoFit()) {
    // Refit only when the data leaves the view or shrinks well inside it.
    const double wanted = fitScale();
    const double now = view_.scale();
    if (!fitted_ || wanted < now || wanted > now / 0.6) applyFit(wanted);
  }
  if (hovering_) updateHover();
  update();
}

bool ScanView::isRemoved(std::size_t i) const {
  return has_filtered_ && filtered_.size() == scan_.size() && i < scan_.size() && scan_.valid(i) &&
         !filtered_.valid(i);
}

void ScanView::setScanKind(ScanKind kind) {
  if (kind == scan_kind_) return;
  scan_kind_ = kind;
  updateHover();
  update();
}

void ScanView::clearScan() {
  has_scan_ = false;
  scan_ = LaserScan();
  has_filtered_ = false;
  filtered_ = LaserScan();
  removed_ = 0;
  fitted_ = false;
  if (view_.autoFit()) applyFit(fitScale());
  updateHover();
  update();
}

void ScanView::setStale(bool stale, const QString& reason) {
  if (stale == stale_ && reason == stale_reason_) return;
  stale_ = stale;
  stale_reason_ = reason;
  update();
}

void ScanView::setPlaceholderText(const QString& text) {
  placeholder_ = text;
  update();
}

void ScanView::setShowRangeRings(bool on) {
  show_rings_ = on;
  update();
}
void ScanView::setShowFieldOfView(bool on) {
  show_fov_ = on;
  update();
}
void ScanView::setShowValidBand(bool on) {
  show_band_ = on;
  update();
}
void ScanView::setShowContour(bool on) {
  show_contour_ = on;
  update();
}

void ScanView::setColourMode(ColourMode mode) {
  colour_mode_ = mode;
  update();
}

bool ScanView::rssiFallback() const {
  const LaserScan& scan = shownScan();
  return colour_mode_ == ColourMode::Rssi &&
         (!has_scan_ || scan.intensities.size() != scan.ranges.size());
}

void ScanView::updateHover() {
  HoverReadout h;
  h.active = hovering_;
  h.filtered = showsFiltered();
  const LaserScan& scan = shownScan();  // the read-out is of the scan shown
  if (hovering_) {
    const QPointF c = toRobot(hover_pos_);
    h.cursor_x = c.x();
    h.cursor_y = c.y();
    h.cursor_range = std::hypot(c.x(), c.y());
    const double bearing = std::atan2(c.y(), c.x());
    h.cursor_bearing_deg = deg(bearing);
    const double inc = has_scan_ ? std::abs(static_cast<double>(scan.angle_increment)) : 0.0;
    if (inc > 0.0) {
      h.cursor_dmin_mm = 1000.0 * detect::minDetectableSizeAtRange(h.cursor_range, inc);
      // Nearest beam by bearing; angles in the scan may run either way round.
      const double step = scan.angle_increment;
      // atan2 gives -180..180 deg; a scan may run e.g. 0..360 deg, so try a turn either way.
      for (const double b : {bearing, bearing + 2.0 * M_PI, bearing - 2.0 * M_PI}) {
        const double k = std::round((b - scan.angle_min) / step);
        if (k < 0.0 || k >= static_cast<double>(scan.size())) continue;
        const auto i = static_cast<std::size_t>(k);
        const double a = scan.angle(i);
        if (std::abs(b - a) <= inc / 2.0 + 1e-6) {
          h.on_beam = true;
          h.beam = static_cast<int>(i);
          h.angle_deg = deg(a);
          if (scan.valid(i)) {
            h.has_return = true;
            h.range = scan.ranges[i];
            h.x = h.range * std::cos(a);
            h.y = h.range * std::sin(a);
            h.dmin_mm = 1000.0 * detect::minDetectableSizeAtRange(h.range, inc);
          } else if (h.filtered && isRemoved(i)) {
            h.removed = true;
            h.raw_range = scan_.ranges[i];
          }
          if (scan.intensities.size() == scan.ranges.size()) {
            h.has_rssi = true;
            h.rssi = scan.intensities[i];
          }
          break;
        }
      }
    }
  }
  hover_ = h;
}

bool ScanView::event(QEvent* e) {
  if (e->type() == QEvent::ToolTip) {
    auto* help = static_cast<QHelpEvent*>(e);
    if (hover_.active && has_scan_) {
      QToolTip::showText(
          help->globalPos(),
          tr("<b>Beam read-out</b><br>The beam nearest the cursor's bearing (within half a "
             "step).<br>D<sub>min</sub>: the smallest object two neighbouring beams resolve, "
             "\u221a(r\u2081\u00b2 + r\u2082\u00b2 \u2212 2 r\u2081 r\u2082 cos \u03b1), here "
             "with r\u2081 = r\u2082 = r:<br>D<sub>min</sub> = 2 r sin(\u03b1/2), "
             "\u03b1 = the scan's angular step (%1\u00b0).")
              .arg(deg(std::abs(scan_.angle_increment)), 0, 'f', 3),
          this);
    } else {
      QToolTip::hideText();
    }
    return true;
  }
  return QWidget::event(e);
}

QPointF ScanView::toWidget(double x, double y) const {
  return view_.toWidget(QPointF(-y, x), size());
}

QPointF ScanView::toRobot(const QPointF& w) const {
  const QPointF plane = view_.toPlane(w, size());
  return {plane.y(), -plane.x()};
}

void ScanView::fit() {
  view_.setAutoFit(true);
  applyFit(fitScale());
  update();
  emit viewChanged();
}

void ScanView::zoomIn() {
  using V = ViewTransform;
  zoomAbout(QPointF(width() / 2.0, height() / 2.0), V::kWheelStep * V::kWheelStep);
}

void ScanView::zoomOut() {
  using V = ViewTransform;
  zoomAbout(QPointF(width() / 2.0, height() / 2.0), 1.0 / (V::kWheelStep * V::kWheelStep));
}

double ScanView::rangeMin() const { return has_scan_ ? shownScan().range_min : 0.5; }
double ScanView::rangeMax() const { return has_scan_ ? shownScan().range_max : 20.0; }
double ScanView::rawRangeMax() const { return has_scan_ ? scan_.range_max : 20.0; }

void ScanView::fieldOfView(double& from, double& to) const {
  if (has_scan_ && scan_.size() >= 2) {
    from = std::min(scan_.angle_min, scan_.angleMax());
    to = std::max(scan_.angle_min, scan_.angleMax());
  } else {
    from = kDefaultFovFrom;
    to = kDefaultFovTo;
  }
}

double ScanView::fitScale() const {
  // Half extents the view must show around the robot: forward/back (screen vertical) and
  // left/right (screen horizontal). With no valid point, the whole valid band.
  double ex = 0.0, ey = 0.0;
  if (has_scan_) {
    for (std::size_t i = 0; i < scan_.size(); ++i) {
      if (!scan_.valid(i)) continue;
      const double a = scan_.angle(i);
      ex = std::max(ex, std::abs(scan_.ranges[i] * std::cos(a)));
      ey = std::max(ey, std::abs(scan_.ranges[i] * std::sin(a)));
    }
  }
  if (ex <= 0.0 && ey <= 0.0) ex = ey = rawRangeMax();
  ex = std::max(ex, 1.0) * kFitMargin;
  ey = std::max(ey, 1.0) * kFitMargin;
  const double half_w = std::max(40.0, width() / 2.0 - 8.0);
  const double half_h = std::max(40.0, height() / 2.0 - 8.0);
  // Left/right is the screen's horizontal, forward/back its vertical.
  return view_.fitScale(QSizeF(ey, ex), QSizeF(half_w, half_h));
}

void ScanView::applyFit(double scale) {
  view_.setView(scale, QPointF());  // the robot at the centre
  fitted_ = true;
  if (hovering_) updateHover();
}

void ScanView::zoomAbout(const QPointF& pos, double factor) {
  if (!view_.zoomAbout(pos, factor, size())) return;
  if (hovering_) updateHover();
  update();
  emit viewChanged();
}

// ---- events ----

void ScanView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  if (view_.autoFit()) applyFit(fitScale());
}

void ScanView::wheelEvent(QWheelEvent* event) {
  zoomAbout(event->position(), ViewTransform::wheelFactor(event->angleDelta().y()));
  event->accept();
}

void ScanView::mousePressEvent(QMouseEvent* event) {
  if (ViewTransform::isPanButton(event->button())) {
    view_.beginDrag(event->localPos());
    setCursor(Qt::ClosedHandCursor);
    event->accept();
    return;
  }
  QWidget::mousePressEvent(event);
}

void ScanView::mouseMoveEvent(QMouseEvent* event) {
  hovering_ = true;
  hover_pos_ = event->localPos();
  if (view_.dragTo(event->localPos())) emit viewChanged();
  updateHover();
  emit cursorMoved(toRobot(hover_pos_));
  update();
}

void ScanView::mouseReleaseEvent(QMouseEvent* event) {
  if (view_.dragging() && ViewTransform::isPanButton(event->button())) {
    view_.endDrag();
    setCursor(Qt::CrossCursor);
    event->accept();
    return;
  }
  QWidget::mouseReleaseEvent(event);
}

void ScanView::mouseDoubleClickEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) {
    fit();
    event->accept();
    return;
  }
  QWidget::mouseDoubleClickEvent(event);
}

void ScanView::leaveEvent(QEvent* event) {
  hovering_ = false;
  updateHover();
  update();
  QWidget::leaveEvent(event);
}

// ---- painting ----

void ScanView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setRenderHint(QPainter::TextAntialiasing, true);
  paintBackground(p);
  if (show_band_) paintValidBand(p);
  if (show_rings_) paintRings(p);
  if (show_fov_) paintFieldOfView(p);
  if (has_scan_) paintScan(p);
  paintRobot(p);
  if (has_scan_ && hover_.active) paintHover(p);
  paintOverlay(p);
}

void ScanView::paintBackground(QPainter& p) const {
  const QPointF c(width() / 2.0, height() / 2.0);
  QRadialGradient g(c, std::hypot(width(), height()) / 2.0);
  g.setColorAt(0.0, kBackgroundCentre);
  g.setColorAt(1.0, kBackgroundEdge);
  p.fillRect(rect(), g);
}

void ScanView::paintValidBand(QPainter& p) const {
  double from = 0, to = 0;
  fieldOfView(from, to);
  const QPointF o = toWidget(0, 0);
  const double rin = rangeMin() * view_.scale();
  const double rout = rangeMax() * view_.scale();
  const QRectF outer(o.x() - rout, o.y() - rout, 2 * rout, 2 * rout);
  const QRectF inner(o.x() - rin, o.y() - rin, 2 * rin, 2 * rin);
  // Qt's arc angles run counter-clockwise from 3 o'clock; robot angle 0 points up (90 there).
  const double start = 90.0 + deg(from);
  const double span = deg(to - from);
  QPainterPath band;
  band.arcMoveTo(outer, start);
  band.arcTo(outer, start, span);
  band.arcTo(inner, start + span, -span);
  band.closeSubpath();
  p.setPen(Qt::NoPen);
  p.setBrush(kBand);
  p.drawPath(band);

  QPen edge(kBandEdge, 1.2);
  p.setPen(edge);
  p.setBrush(Qt::NoBrush);
  QPainterPath arcs;
  arcs.arcMoveTo(outer, start);
  arcs.arcTo(outer, start, span);
  arcs.arcMoveTo(inner, start);
  arcs.arcTo(inner, start, span);
  p.drawPath(arcs);
}

void ScanView::paintRings(QPainter& p) const {
  const QPointF o = toWidget(0, 0);
  const double rmax = rawRangeMax();
  // The farthest widget corner: rings beyond it are invisible.
  double reach = 0.0;
  for (const QPointF& corner :
       {QPointF(0, 0), QPointF(width(), 0), QPointF(0, height()), QPointF(width(), height())}) {
    reach = std::max(reach, QLineF(o, corner).length());
  }
  const double ring_step = view_.scale() >= 6.0 ? 1.0 : 5.0;  // keep rings at least ~6 px apart
  const double label_step = std::max(1.0, ViewTransform::niceStep(34.0 / view_.scale()));

  QFont f = font();
  f.setPixelSize(11);
  p.setFont(f);
  const QFontMetricsF fm(f);

  // Axes: x forward (up) and y left, faint.
  p.setPen(QPen(kAxis, 1.0, Qt::DashLine));
  const double axis = std::min(rmax * view_.scale(), reach);
  p.drawLine(QPointF(o.x(), o.y() - axis), QPointF(o.x(), o.y() + axis));
  p.drawLine(QPointF(o.x() - axis, o.y()), QPointF(o.x() + axis, o.y()));

  const int rings = static_cast<int>(std::floor(rmax / ring_step + 1e-9));
  for (int k = 1; k <= rings; ++k) {
    const double r = k * ring_step;
    const double rp = r * view_.scale();
    if (rp > reach + 1.0) break;
    const bool major = std::fmod(r + 1e-9, 5.0) < 1e-6;
    p.setPen(QPen(major ? kRingMajor : kRingMinor, major ? 1.2 : 1.0));
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(o, rp, rp);
  }
  // Labels straight behind the robot: the scanner's blind sector, so no points hide them.
  for (int k = 1; k <= static_cast<int>(std::floor(rmax / label_step + 1e-9)); ++k) {
    const double r = k * label_step;
    if (r * view_.scale() > reach + 1.0) break;
    const QPointF at = toWidget(-r, 0);
    const QString text = metresText(r);
    const QRectF box(at.x() - fm.horizontalAdvance(text) / 2.0 - 3, at.y() - fm.height() / 2.0,
                     fm.horizontalAdvance(text) + 6, fm.height());
    p.setPen(Qt::NoPen);
    p.setBrush(kBackgroundEdge);
    p.drawRoundedRect(box, 3, 3);
    p.setPen(kRingLabel);
    p.drawText(box, Qt::AlignCenter, text);
  }
}

void ScanView::paintFieldOfView(QPainter& p) const {
  double from = 0, to = 0;
  fieldOfView(from, to);
  const double r = rawRangeMax();
  QPen pen(kFov, 1.3, Qt::DashLine);
  pen.setDashPattern({6, 4});
  QFont f = font();
  f.setPixelSize(11);
  p.setFont(f);
  const QFontMetricsF fm(f);
  for (double a : {from, to}) {
    const QPointF a0 = toWidget(rangeMin() * std::cos(a), rangeMin() * std::sin(a));
    const QPointF a1 = toWidget(r * std::cos(a), r * std::sin(a));
    p.setPen(pen);
    p.drawLine(a0, a1);
    // Label a little way out along the boundary, where it is on screen.
    const double lr = std::min(r, 0.8 * std::min(width(), height()) / 2.0 / view_.scale());
    const QPointF at = toWidget(lr * std::cos(a), lr * std::sin(a));
    const QString text = signedDeg(deg(a));
    const double w = fm.horizontalAdvance(text);
    // Offset the label to the outside of the field of view.
    const QPointF outward = (a < 0 ? QPointF(10, 0) : QPointF(-10 - w, 0));
    p.setPen(kFov);
    p.drawText(at + outward + QPointF(0, fm.ascent() / 2.0), text);
  }
}

void ScanView::paintScan(QPainter& p) const {
  const LaserScan& scan = shownScan();
  const QColor plain = stale_ ? kPointStale : kPoint;
  const bool coloured = !stale_ && (colour_mode_ == ColourMode::Range ||
                                    (colour_mode_ == ColourMode::Rssi && !rssiFallback()));
  float rssi_max = 0.0f;
  if (coloured && colour_mode_ == ColourMode::Rssi) {
    for (std::size_t i = 0; i < scan.size(); ++i) {
      if (scan.valid(i)) rssi_max = std::max(rssi_max, scan.intensities[i]);
    }
  }
  // Points grouped by colour bin: one drawPoints call per bin.
  auto& bins = bins_;
  for (auto& b : bins) b.clear();  // keeps the capacity (Qt >= 5.7)
  const double lo = scan.range_min, hi = scan.range_max;
  auto& contour = contour_;
  contour.clear();
  bool have_prev = false;
  QPointF prev;
  float prev_r = 0.0f;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!scan.valid(i)) {
      have_prev = false;
      continue;
    }
    const float r = scan.ranges[i];
    const double a = scan.angle(i);
    const QPointF w = toWidget(r * std::cos(a), r * std::sin(a));
    int bin = 0;
    if (coloured) {
      const double t = colour_mode_ == ColourMode::Range
                           ? (hi > lo ? (r - lo) / (hi - lo) : 0.0)
                           : (rssi_max > 0.0f ? scan.intensities[i] / rssi_max : 0.0);
      bin = std::clamp(static_cast<int>(std::lround(t * (kColourBins - 1))), 0, kColourBins - 1);
    }
    bins[bin].push_back(w);
    // Neighbouring beams on one surface: a range jump of at most 5 cm plus 3 % (a wall seen at
    // 70 deg incidence); larger jumps are edges between objects and stay open.
    if (have_prev && std::abs(r - prev_r) < 0.05f + 0.03f * r) contour.push_back(QLineF(prev, w));
    prev = w;
    prev_r = r;
    have_prev = true;
  }
  if (show_contour_ && !contour.isEmpty()) {
    QColor c = coloured ? QColor(0xc8, 0xd0, 0xdc) : plain;
    c.setAlpha(coloured ? 60 : 90);
    p.setPen(QPen(c, 1.2));
    p.drawLines(contour);
  }
  const double dot = std::clamp(view_.scale() * 0.03, 3.0, 5.0);  // ~3 cm, readable at any zoom
  const auto& stops = colour_mode_ == ColourMode::Range ? kRangeRamp : kRssiRamp;
  for (int b = 0; b < kColourBins; ++b) {
    if (bins[b].isEmpty()) continue;
    const QColor colour = coloured ? ramp(stops, b / double(kColourBins - 1)) : plain;
    p.setPen(QPen(colour, dot, Qt::SolidLine, Qt::RoundCap));
    p.drawPoints(bins[b].constData(), bins[b].size());
  }
  if (showsFiltered() && removed_ > 0) {
    // Where the raw scan had the returns the filters removed.
    auto& removed = removed_points_;
    removed.clear();
    for (std::size_t i = 0; i < scan_.size(); ++i) {
      if (!isRemoved(i)) continue;
      const double r = scan_.ranges[i], a = scan_.angle(i);
      removed.push_back(toWidget(r * std::cos(a), r * std::sin(a)));
    }
    QColor c = kRemoved;
    if (stale_) c.setAlpha(90);
    p.setPen(QPen(c, 1.1));
    p.setBrush(Qt::NoBrush);
    const double ring = std::max(2.0, dot * 0.6);
    QPainterPath rings;  // one path: a few hundred rings in one draw call
    for (const QPointF& w : removed) rings.addEllipse(w, ring, ring);
    p.drawPath(rings);
  }
}

void ScanView::paintHover(QPainter& p) const {
  const LaserScan& scan = shownScan();
  const HoverReadout& h = hover_;
  QFont f = font();
  f.setPixelSize(12);
  QFont bold = f;
  bold.setBold(true);
  const QFontMetricsF fm(f);
  const double pad = 7.0;
  const double line = fm.height() + 1.0;

  // The beam: from the robot to its hit point, or dashed to the band's edge for no return.
  QStringList lines;
  QString title;
  if (h.on_beam) {
    const double a = h.angle_deg * M_PI / 180.0;
    const QPointF o = toWidget(0, 0);
    if (h.has_return) {
      const QPointF hit = toWidget(h.x, h.y);
      p.setPen(QPen(kHoverBeam, 1.4));
      p.drawLine(o, hit);
      p.setBrush(Qt::NoBrush);
      p.drawEllipse(hit, 6.0, 6.0);
    } else if (h.removed) {
      const QPointF hit = toWidget(h.raw_range * std::cos(a), h.raw_range * std::sin(a));
      p.setPen(QPen(kRemoved, 1.2, Qt::DashLine));
      p.drawLine(o, hit);
      p.setBrush(Qt::NoBrush);
      p.drawEllipse(hit, 6.0, 6.0);
    } else {
      QPen pen(kHoverNoReturn, 1.2, Qt::DashLine);
      p.setPen(pen);
      p.drawLine(o, toWidget(rangeMax() * std::cos(a), rangeMax() * std::sin(a)));
    }
    title = tr("beam %1 \u00b7 %2").arg(h.beam).arg(signedDeg(h.angle_deg));
    if (h.filtered) title += tr(" \u00b7 filtered");
    if (h.has_return) {
      lines << tr("range %1 m").arg(h.range, 0, 'f', 3);
      lines << tr("x %1 m   y %2 m").arg(h.x, 0, 'f', 3).arg(h.y, 0, 'f', 3);
      if (h.has_rssi) lines << tr("RSSI %1").arg(h.rssi, 0, 'f', 0);
      lines << tr("D_min %1 mm at %2 m").arg(h.dmin_mm, 0, 'f', 1).arg(h.range, 0, 'f', 2);
    } else if (h.removed) {
      lines << tr("removed by the filters");
      lines << tr("raw range %1 m").arg(h.raw_range, 0, 'f', 3);
    } else {
      lines << tr("no return");
      if (h.has_rssi) lines << tr("RSSI %1").arg(h.rssi, 0, 'f', 0);
    }
  } else {
    title = tr("outside the field of view");
  }
  if (!h.has_return) {
    lines << tr("D_min %1 mm at cursor %2 m")
                 .arg(h.cursor_dmin_mm, 0, 'f', 1)
                 .arg(h.cursor_range, 0, 'f', 2);
  }
  lines << tr("step %1\u00b0 \u00b7 2r\u00b7sin(\u03b1/2)")
               .arg(deg(std::abs(scan.angle_increment)), 0, 'f', 2);

  double w = QFontMetricsF(bold).horizontalAdvance(title);
  for (const QString& s : lines) w = std::max(w, fm.horizontalAdvance(s));
  QRectF box(0, 0, w + 2 * pad, line * (lines.size() + 1) + pad);
  // Below right of the cursor, flipped to stay inside the widget.
  QPointF at = hover_pos_ + QPointF(16, 16);
  if (at.x() + box.width() > width() - 4) at.setX(hover_pos_.x() - 16 - box.width());
  if (at.y() + box.height() > height() - 4) at.setY(hover_pos_.y() - 16 - box.height());
  at.setX(std::max(4.0, at.x()));
  at.setY(std::max(4.0, at.y()));
  box.moveTopLeft(at);
  drawPanel(p, box);
  p.setFont(bold);
  p.setPen(kText);
  p.drawText(QPointF(box.left() + pad, box.top() + pad / 2 + fm.ascent() + 1), title);
  p.setFont(f);
  for (int i = 0; i < lines.size(); ++i) {
    p.setPen(i + 1 == lines.size() ? kTextDim : kText);
    p.drawText(QPointF(box.left() + pad, box.top() + pad / 2 + fm.ascent() + 1 + line * (i + 1)),
               lines[i]);
  }
}

void ScanView::paintLegend(QPainter& p, double top, const QRectF& avoid) const {
  const LaserScan& scan = shownScan();
  if (colour_mode_ == ColourMode::Plain) return;
  QFont f = font();
  f.setPixelSize(11);
  p.setFont(f);
  const QFontMetricsF fm(f);
  const double pad = 8.0;
  if (rssiFallback()) {
    const QString text = tr("RSSI: no intensities in this scan \u2014 plain colour");
    const double tw = fm.horizontalAdvance(text);
    QRectF box(width() - pad - tw - 2 * pad, top, tw + 2 * pad, fm.height() + pad);
    if (box.intersects(avoid)) box.moveTop(avoid.bottom() + 6);
    drawPanel(p, box);
    p.setPen(kTextDim);
    p.drawText(box, Qt::AlignCenter, text);
    return;
  }
  const bool range = colour_mode_ == ColourMode::Range;
  QString lo_text, hi_text;
  const QString title = range ? tr("range") : tr("RSSI");
  if (range) {
    lo_text = QStringLiteral("%1 m").arg(scan.range_min, 0, 'f', 1);
    hi_text = QStringLiteral("%1 m").arg(scan.range_max, 0, 'f', 0);
  } else {
    float mx = 0.0f;
    for (std::size_t i = 0; i < scan.size(); ++i) {
      if (scan.valid(i)) mx = std::max(mx, scan.intensities[i]);
    }
    lo_text = QStringLiteral("0");
    hi_text = QString::number(mx, 'f', 0);
  }
  const double bar_w = 150.0, bar_h = 8.0;
  const double bw = bar_w + 2 * pad;
  QRectF box(width() - pad - bw, top, bw, 2 * fm.height() + bar_h + pad + 4);
  if (box.intersects(avoid)) box.moveTop(avoid.bottom() + 6);
  drawPanel(p, box);
  p.setPen(kTextDim);
  p.drawText(QRectF(box.left() + pad, box.top() + 3, bar_w, fm.height()), Qt::AlignLeft, title);
  const QRectF bar(box.left() + pad, box.top() + 4 + fm.height(), bar_w, bar_h);
  QLinearGradient g(bar.topLeft(), bar.topRight());
  const auto& stops = range ? kRangeRamp : kRssiRamp;
  for (std::size_t k = 0; k < stops.size(); ++k)
    g.setColorAt(k / double(stops.size() - 1), QColor(stops[k]));
  p.setPen(Qt::NoPen);
  p.setBrush(g);
  p.drawRect(bar);
  p.setPen(kTextDim);
  const QRectF labels(bar.left(), bar.bottom() + 1, bar_w, fm.height());
  p.drawText(labels, Qt::AlignLeft, lo_text);
  p.drawText(labels, Qt::AlignRight, hi_text);
}

void ScanView::paintRobot(QPainter& p) const {
  const QPointF o = toWidget(0, 0);
  // The LMS100 housing (105 x 102 mm) to scale when it is large enough to see.
  const double body = 0.105 * view_.scale();
  if (body > 18.0) {
    p.setPen(QPen(QColor(255, 255, 255, 60), 1.0));
    p.setBrush(QColor(0x30, 0x36, 0x40, 200));
    p.drawRoundedRect(QRectF(o.x() - body / 2, o.y() - body / 2, body, body), body * 0.12,
                      body * 0.12);
  }
  // A chevron pointing forward (screen up), constant size.
  QPainterPath chevron;
  chevron.moveTo(o + QPointF(0, -13));
  chevron.lineTo(o + QPointF(8.5, 9));
  chevron.lineTo(o + QPointF(0, 4.5));
  chevron.lineTo(o + QPointF(-8.5, 9));
  chevron.closeSubpath();
  p.setPen(QPen(QColor(0, 0, 0, 170), 2.0));
  p.setBrush(QColor(0xf2, 0xf4, 0xf7));
  p.drawPath(chevron);
}

void ScanView::paintOverlay(QPainter& p) const {
  const LaserScan& scan = shownScan();
  QFont f = font();
  f.setPixelSize(12);
  QFont bold = f;
  bold.setBold(true);
  const QFontMetricsF fm(f);
  const double pad = 8.0;
  const double line = fm.height() + 2.0;

  // Top left: what is shown.
  QStringList lines;
  QString title;
  if (has_scan_) {
    double from = 0, to = 0;
    fieldOfView(from, to);
    const std::size_t valid = scan.validCount();
    double nearest = 0.0;
    for (std::size_t i = 0; i < scan.size(); ++i) {
      if (scan.valid(i) && (nearest == 0.0 || scan.ranges[i] < nearest))
        nearest = scan.ranges[i];
    }
    title = (stale_ ? tr("Last scan") : tr("Live scan")) +
            (showsFiltered() ? tr(" \u00b7 filtered") : tr(" \u00b7 raw"));
    lines << tr("%1 beams \u00b7 %2\u00b0 step \u00b7 %3 \u2026 %4")
                 .arg(scan.size())
                 .arg(deg(scan.angle_increment), 0, 'f', 2)
                 .arg(signedDeg(deg(from)), signedDeg(deg(to)));
    lines << tr("valid %1 (%2 %) \u00b7 nearest %3")
                 .arg(valid)
                 .arg(scan.size() ? 100.0 * valid / scan.size() : 0.0, 0, 'f', 0)
                 .arg(nearest > 0 ? QStringLiteral("%1 m").arg(nearest, 0, 'f', 2) : tr("\u2014"));
    lines << tr("scan #%1 \u00b7 band %2\u2013%3 m")
                 .arg(scan.scan_counter)
                 .arg(scan.range_min, 0, 'f', 1)
                 .arg(scan.range_max, 0, 'f', scan.range_max < 10 ? 1 : 0);
    if (showsFiltered()) {
      lines << tr("%1 returns removed by the filters (rings)").arg(removed_);
    } else if (scan_kind_ == ScanKind::Raw && removed_ > 0) {
      lines << tr("the filters remove %1 of these returns (Filtered)").arg(removed_);
    } else if (scan_kind_ == ScanKind::Filtered) {
      lines << tr("no filtered scan (mapping is off or has not started): raw shown");
    }
  } else {
    title = tr("Scan view");
    lines << tr("robot frame \u00b7 x forward (up) \u00b7 y left");
  }
  double w = QFontMetricsF(bold).horizontalAdvance(title);
  for (const QString& s : lines) w = std::max(w, fm.horizontalAdvance(s));
  const QRectF info(pad, pad, w + 2 * pad, line * (lines.size() + 1) + pad);
  drawPanel(p, info);
  p.setFont(bold);
  p.setPen(stale_ ? kTextDim : kText);
  p.drawText(QPointF(info.left() + pad, info.top() + pad / 2 + fm.ascent() + 1), title);
  p.setFont(f);
  p.setPen(kTextDim);
  for (int i = 0; i < lines.size(); ++i) {
    p.drawText(QPointF(info.left() + pad, info.top() + pad / 2 + fm.ascent() + 1 + line * (i + 1)),
               lines[i]);
  }

  // Top right: the frame convention.
  {
    const QString text = tr("x \u2191 forward   y \u2190 left");
    const double tw = fm.horizontalAdvance(text);
    const QRectF box(width() - pad - tw - 2 * pad, pad, tw + 2 * pad, line + pad / 2);
    drawPanel(p, box);
    p.setPen(kTextDim);
    p.drawText(box, Qt::AlignCenter, text);
    if (has_scan_) paintLegend(p, box.bottom() + 6, info);
    p.setFont(f);
  }

  // Bottom right: a scale bar.
  paintScaleBar(p, size(), view_.scale(), 80.0, fm, kText, kPanel);

  // Bottom left: the cursor position.
  if (hovering_) {
    const QPointF r = toRobot(hover_pos_);
    const double range = std::hypot(r.x(), r.y());
    const QString text = tr("x %1 m   y %2 m   r %3 m   %4")
                             .arg(r.x(), 0, 'f', 2)
                             .arg(r.y(), 0, 'f', 2)
                             .arg(range, 0, 'f', 2)
                             .arg(signedDeg(deg(std::atan2(r.y(), r.x()))));
    const double tw = fm.horizontalAdvance(text);
    const QRectF box(pad, height() - pad - line - pad / 2, tw + 2 * pad, line + pad / 2);
    drawPanel(p, box);
    p.setPen(kText);
    p.drawText(box, Qt::AlignCenter, text);
  }

  // Centre: why nothing (new) is shown.
  const QString banner = !has_scan_ ? placeholder_ : (stale_ ? stale_reason_ : QString());
  if (!banner.isEmpty()) {
    QFont big = f;
    big.setPixelSize(15);
    const QFontMetricsF bm(big);
    const double tw = bm.horizontalAdvance(banner);
    // Over a stale scan the banner sits at the bottom, in the blind sector behind the robot, and
    // above the scale bar, which a narrow view puts under it.
    const double bh = bm.height() + 14;
    const double bottom = height() - pad - (line + 14) - pad;
    const QRectF box(width() / 2.0 - tw / 2 - 14, has_scan_ ? bottom - bh : height() * 0.28,
                     tw + 28, bh);
    drawPanel(p, box);
    p.setFont(big);
    p.setPen(kText);
    p.drawText(box, Qt::AlignCenter, banner);
  }
}

}  // namespace lidarmap::widgets
