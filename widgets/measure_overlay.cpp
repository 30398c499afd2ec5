#include "measure_overlay.h"

#include <QFontMetricsF>
#include <QPainter>
#include <QPainterPath>
#include <cmath>

#include "map_view.h"

namespace lidarmap::widgets {

namespace {

constexpr double kPi = 3.14159265358979323846;
const QColor kMeasure(0xff, 0xc1, 0x07);   // amber
const QColor kSelected(0x4d, 0xd0, 0xe1);  // cyan
const QColor kPending(0xff, 0x6e, 0x40);   // the one being made
const QColor kLabelBack(0x0b, 0x0d, 0x11, 210);
const QColor kLabelText(0xf1, 0xf3, 0xf5);

QPointF toQ(const MapView& v, const measure::MapPoint& p) { return v.toWidget(p.x, p.y); }

void drawLabel(QPainter& p, const QPointF& at, const QString& text, const QColor& edge) {
  QFont f = p.font();
  f.setPixelSize(11);
  f.setBold(true);
  p.setFont(f);
  const QFontMetricsF fm(f);
  const double w = fm.horizontalAdvance(text) + 10, h = fm.height() + 4;
  const QRectF box(at.x() - w / 2, at.y() - h - 6, w, h);
  p.setPen(QPen(edge, 1.2));
  p.setBrush(kLabelBack);
  p.drawRoundedRect(box, 4, 4);
  p.setPen(kLabelText);
  p.drawText(box, Qt::AlignCenter, text);
}

// The points as a line with a halo, a dot at every point, and the arc of an angle.
void drawShape(QPainter& p, const MapView& v, measure::MeasurementKind kind,
               const std::vector<QPointF>& pts, const QColor& colour) {
  if (pts.empty()) return;
  QPolygonF line;
  for (const QPointF& q : pts) line << q;
  p.setBrush(Qt::NoBrush);
  p.setPen(QPen(QColor(0, 0, 0, 170), 4.0, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
  p.drawPolyline(line);
  p.setPen(QPen(colour, 2.0, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
  p.drawPolyline(line);
  if (kind == measure::MeasurementKind::kAngle && pts.size() == 3) {
    const QPointF a = pts[0] - pts[1], c = pts[2] - pts[1];
    const double r =
        std::min({26.0, std::hypot(a.x(), a.y()) * 0.6, std::hypot(c.x(), c.y()) * 0.6});
    if (r > 4.0) {
      // Screen y is down: angles in Qt's drawArc are counter-clockwise with y up.
      const double aa = std::atan2(-a.y(), a.x()) * 180.0 / kPi;
      const double ca = std::atan2(-c.y(), c.x()) * 180.0 / kPi;
      double span = ca - aa;
      while (span > 180.0) span -= 360.0;
      while (span < -180.0) span += 360.0;
      p.setPen(QPen(colour, 1.4, Qt::DashLine));
      p.drawArc(QRectF(pts[1].x() - r, pts[1].y() - r, 2 * r, 2 * r),
                static_cast<int>(std::lround(aa * 16)), static_cast<int>(std::lround(span * 16)));
    }
  }
  (void)v;
  for (const QPointF& q : pts) {
    p.setPen(QPen(QColor(0, 0, 0, 200), 1.2));
    p.setBrush(colour);
    p.drawEllipse(q, 3.6, 3.6);
  }
}

QPointF labelAnchor(measure::MeasurementKind kind, const std::vector<QPointF>& pts) {
  if (kind == measure::MeasurementKind::kAngle && pts.size() == 3) {
    // Inside the angle, along its bisector, clear of the arc.
    const auto unit = [](const QPointF& d) {
      const double n = std::hypot(d.x(), d.y());
      return n > 0 ? d / n : QPointF();
    };
    QPointF b = unit(pts[0] - pts[1]) + unit(pts[2] - pts[1]);
    b = std::hypot(b.x(), b.y()) > 1e-6 ? unit(b) : QPointF(0, -1);
    return pts[1] + b * 48.0 + QPointF(0, 10);
  }
  if (kind == measure::MeasurementKind::kAngle && pts.size() >= 2) return pts[1];
  if (pts.size() == 2) return (pts[0] + pts[1]) / 2.0;
  return pts.back();
}

}  // namespace

MeasureOverlay::MeasureOverlay(MapView* view) : QObject(view), view_(view) {}

measure::UncertaintyModel MeasureOverlay::model() const {
  measure::UncertaintyModel m;
  if (view_->map() && view_->map()->resolution > 0.0) m.resolution = view_->map()->resolution;
  return m;
}

measure::MapPoint MeasureOverlay::pointAt(const QPointF& widget_pos, bool* snapped) const {
  const QPointF w = view_->toWorld(widget_pos);
  measure::MapPoint p{w.x(), w.y()};
  if (snapped) *snapped = false;
  const auto map = view_->map();
  if (snap_ && map) {
    const measure::GridView g{map->width,    map->height,   map->resolution,
                              map->origin_x, map->origin_y, map->cells.data()};
    if (map->cells.size() == static_cast<std::size_t>(map->width) * map->height) {
      if (const auto s = measure::snapToWall(g, p, snap_options_)) {
        p = *s;
        if (snapped) *snapped = true;
      }
    }
  }
  return p;
}

QString MeasureOverlay::formatValue(measure::MeasurementKind kind,
                                    const measure::MeasuredValue& v) {
  if (kind == measure::MeasurementKind::kAngle) {
    return QStringLiteral("%1\u00b0 \u00b1 %2\u00b0")
        .arg(v.value * 180.0 / kPi, 0, 'f', 1)
        .arg(v.expanded * 180.0 / kPi, 0, 'f', 1);
  }
  return QStringLiteral("%1 m \u00b1 %2 m").arg(v.value, 0, 'f', 3).arg(v.expanded, 0, 'f', 3);
}

measure::MeasurementKind MeasureOverlay::kind() const {
  switch (tool_) {
    case MeasureTool::kPolyline:
      return measure::MeasurementKind::kPolyline;
    case MeasureTool::kAngle:
      return measure::MeasurementKind::kAngle;
    default:
      return measure::MeasurementKind::kDistance;
  }
}

void MeasureOverlay::setTool(MeasureTool tool) {
  if (tool == tool_) return;
  tool_ = tool;
  pending_.clear();
  view_->update();
  emit toolChanged(tool_);
}

void MeasureOverlay::setSnapToWalls(bool on) {
  snap_ = on;
  view_->update();
}

void MeasureOverlay::setMeasurements(const std::vector<ShownMeasurement>& shown) {
  shown_ = shown;
  view_->update();
}

bool MeasureOverlay::click(const QPointF& widget_pos) {
  if (!active()) return false;
  const measure::MapPoint p = pointAt(widget_pos);
  // A second click on the same spot adds nothing (a zero-length segment measures nothing).
  if (!pending_.empty() && measure::distance(pending_.back(), p) < 1e-9) return true;
  pending_.push_back(p);
  const int max = measure::maximumPoints(kind());
  if (max > 0 && static_cast<int>(pending_.size()) >= max) emitFinished();
  view_->update();
  return true;
}

bool MeasureOverlay::finish() {
  if (!active() || static_cast<int>(pending_.size()) < measure::minimumPoints(kind())) return false;
  emitFinished();
  view_->update();
  return true;
}

void MeasureOverlay::emitFinished() {
  measure::Measurement m{kind(), pending_};
  pending_.clear();
  if (measure::validate(m)) emit measurementFinished(m);
}

bool MeasureOverlay::cancel() {
  if (!pending_.empty()) {
    pending_.clear();
    view_->update();
    return true;
  }
  if (active()) {
    setTool(MeasureTool::kNone);
    return true;
  }
  return false;
}

void MeasureOverlay::hover(const QPointF& widget_pos, bool inside) {
  hovering_ = inside;
  hover_ = widget_pos;
}

void MeasureOverlay::paint(QPainter& p) const {
  p.save();
  p.setRenderHint(QPainter::Antialiasing, true);
  for (const ShownMeasurement& s : shown_) {
    std::vector<QPointF> pts;
    for (const measure::MapPoint& q : s.measurement.points) pts.push_back(toQ(*view_, q));
    const QColor colour = s.selected ? kSelected : kMeasure;
    drawShape(p, *view_, s.measurement.kind, pts, colour);
    if (!pts.empty() && !s.label.isEmpty())
      drawLabel(p, labelAnchor(s.measurement.kind, pts), s.label, colour);
  }
  if (active()) {
    // The measurement being made, with the cursor's (snapped) point as its next one.
    std::vector<measure::MapPoint> pts = pending_;
    bool snapped = false;
    if (hovering_) pts.push_back(pointAt(hover_, &snapped));
    std::vector<QPointF> q;
    for (const measure::MapPoint& m : pts) q.push_back(toQ(*view_, m));
    drawShape(p, *view_, kind(), q, kPending);
    if (hovering_ && snapped) {  // a ring where the point will snap to
      p.setPen(QPen(kPending, 1.5));
      p.setBrush(Qt::NoBrush);
      p.drawEllipse(q.back(), 7.0, 7.0);
    }
    const measure::Measurement m{kind(), pts};
    if (const auto v = measure::evaluate(m, model()); v.ok() && !q.empty())
      drawLabel(p, labelAnchor(kind(), q), formatValue(kind(), *v), kPending);
    else if (pts.size() >= 2 && kind() == measure::MeasurementKind::kAngle && q.size() == 2)
      drawLabel(p, q.back(),
                QStringLiteral("%1 m").arg(measure::distance(pts[0], pts[1]), 0, 'f', 3), kPending);
  }
  p.restore();
}

}  // namespace lidarmap::widgets
