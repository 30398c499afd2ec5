#include "edit_overlay.h"

#include <QPainter>
#include <QPainterPath>

#include "map_view.h"
#include "measure_overlay.h"

namespace lidarmap::widgets {

namespace {

const QColor kPending(255, 210, 60);
const QColor kKeepout(235, 50, 50);
const QColor kSpeed(255, 150, 30);
const QColor kEditedCells(255, 230, 0, 110);

QPointF toQ(const MapView& v, const edit::MapPoint& p) { return v.toWidget(p.x, p.y); }

QPolygonF polygonOf(const MapView& v, const std::vector<edit::MapPoint>& pts) {
  QPolygonF poly;
  for (const edit::MapPoint& p : pts) poly << toQ(v, p);
  return poly;
}

bool isRectangleTool(EditTool t) { return t == EditTool::kErase || t == EditTool::kCrop; }

}  // namespace

EditOverlay::EditOverlay(MapView* view) : QObject(view), view_(view) {
  static const int id = qRegisterMetaType<edit::MapEdit>("lidarmap::edit::MapEdit");
  (void)id;
}

void EditOverlay::setTool(EditTool tool) {
  pending_.clear();
  if (tool_ == tool) return;
  tool_ = tool;
  if (active()) view_->measureOverlay()->setTool(MeasureTool::kNone);
  emit toolChanged(tool_);
  view_->update();
}

void EditOverlay::setPaintValue(int value) {
  paint_value_ = static_cast<int8_t>(value < 0 ? -1 : value >= 100 ? 100 : 0);
}

void EditOverlay::setSpeedLimit(double speed) { speed_ = speed; }

void EditOverlay::setEdited(std::shared_ptr<const edit::EditedMap> edited) {
  if (edited == edited_) return;
  edited_ = std::move(edited);
  view_->update();
}

void EditOverlay::setShowEditedCells(bool on) {
  show_edited_ = on;
  view_->update();
}

std::size_t EditOverlay::pointsToFinish() const {
  switch (tool_) {
    case EditTool::kErase:
    case EditTool::kCrop:
    case EditTool::kStraighten:
      return 2;
    case EditTool::kFill:
    case EditTool::kOrigin:
      return 1;
    default:
      return 0;
  }
}

bool EditOverlay::click(const QPointF& widget_pos) {
  if (!active()) return false;
  const measure::MapPoint p = view_->measureOverlay()->pointAt(widget_pos);
  // A double click's second press lands on the same spot: no second point there.
  if (!pending_.empty() && pending_.back().x == p.x && pending_.back().y == p.y) return true;
  pending_.push_back(p);
  if (pointsToFinish() > 0 && pending_.size() >= pointsToFinish()) emitEdit();
  view_->update();
  return true;
}

bool EditOverlay::finish() {
  if (!active() || pointsToFinish() > 0) return false;
  const std::size_t need = tool_ == EditTool::kWallLine ? 2 : 3;
  if (pending_.size() < need) return false;
  emitEdit();
  view_->update();
  return true;
}

bool EditOverlay::cancel() {
  if (!active()) return false;
  if (!pending_.empty()) {
    pending_.clear();
  } else {
    setTool(EditTool::kNone);
  }
  view_->update();
  return true;
}

void EditOverlay::hover(const QPointF& widget_pos, bool inside) {
  hover_ = widget_pos;
  hovering_ = inside;
}

void EditOverlay::emitEdit() {
  edit::MapEdit e;
  e.points = pending_;
  e.value = paint_value_;
  switch (tool_) {
    case EditTool::kErase: {
      const edit::MapPoint a = pending_[0], b = pending_[1];
      e.kind = edit::EditKind::kPaintPolygon;
      e.points = {{a.x, a.y}, {b.x, a.y}, {b.x, b.y}, {a.x, b.y}};
      break;
    }
    case EditTool::kPolygon:
      e.kind = edit::EditKind::kPaintPolygon;
      break;
    case EditTool::kWallLine:
      e.kind = edit::EditKind::kPaintLine;
      e.value = 100;
      break;
    case EditTool::kFill:
      e.kind = edit::EditKind::kFill;
      break;
    case EditTool::kCrop:
      e.kind = edit::EditKind::kCrop;
      break;
    case EditTool::kStraighten:
      e.kind = edit::EditKind::kRotate;
      e.angle = edit::levellingAngle(pending_[0], pending_[1]);
      e.points.clear();
      break;
    case EditTool::kOrigin:
      e.kind = edit::EditKind::kSetOrigin;
      break;
    case EditTool::kKeepout:
      e.kind = edit::EditKind::kKeepoutZone;
      break;
    case EditTool::kSpeed:
      e.kind = edit::EditKind::kSpeedZone;
      e.speed = speed_;
      break;
    case EditTool::kNone:
      return;
  }
  pending_.clear();
  emit editFinished(e);
}

void EditOverlay::paintEditedCells(QPainter& p) {
  const edit::EditedMap& e = *edited_;
  const io::OccupancyMap& m = e.map;
  if (imaged_ != edited_) {
    cells_image_ = QImage(m.width, m.height, QImage::Format_ARGB32_Premultiplied);
    cells_image_.fill(Qt::transparent);
    const QRgb on = qPremultiply(kEditedCells.rgba());
    for (int y = 0; y < m.height; ++y) {
      QRgb* row = reinterpret_cast<QRgb*>(cells_image_.scanLine(m.height - 1 - y));
      for (int x = 0; x < m.width; ++x)
        if (e.edited[m.index(x, y)]) row[x] = on;
    }
    imaged_ = edited_;
  }
  const QPointF top_left = view_->toWidget(m.origin_x, m.origin_y + m.height * m.resolution);
  const QPointF bottom_right = view_->toWidget(m.origin_x + m.width * m.resolution, m.origin_y);
  p.drawImage(QRectF(top_left, bottom_right), cells_image_);
}

void EditOverlay::paint(QPainter& p) {
  p.save();
  p.setRenderHint(QPainter::Antialiasing, true);
  if (edited_) {
    if (show_edited_ && edited_->edited_cells > 0) {
      p.setRenderHint(QPainter::SmoothPixmapTransform, false);
      paintEditedCells(p);
    }
    for (const edit::Zone& z : edited_->zones) {
      const bool keepout = z.kind == edit::EditKind::kKeepoutZone;
      const QColor c = keepout ? kKeepout : kSpeed;
      const QPolygonF poly = polygonOf(*view_, z.polygon);
      QColor fill = c;
      fill.setAlpha(60);
      p.setPen(QPen(c.lighter(120), 2.5));
      p.setBrush(QBrush(fill, keepout ? Qt::BDiagPattern : Qt::SolidPattern));
      p.drawPolygon(poly);
      p.setBrush(fill);
      if (keepout) p.drawPolygon(poly);
      const QString label =
          keepout ? tr("keepout")
                  : edited_->speed_type == edit::SpeedLimitType::kPercent
                        ? tr("%1 %").arg(z.speed, 0, 'f', 0)
                        : tr("%1 m/s").arg(z.speed, 0, 'f', 2);
      // The label on a dark plate: the costmap under a keepout zone is lethal magenta.
      const QRectF box = poly.boundingRect();
      QRectF plate = p.fontMetrics().boundingRect(label);
      plate.adjust(-4, -2, 4, 2);
      plate.moveCenter(box.center());
      if (plate.width() < box.width() + 40) {
        p.setPen(Qt::NoPen);
        p.setBrush(QColor(20, 20, 24, 190));
        p.drawRoundedRect(plate, 3, 3);
        p.setPen(c.lighter(150));
        p.drawText(plate, Qt::AlignCenter, label);
      }
    }
  }
  if (active()) {
    std::vector<edit::MapPoint> pts = pending_;
    if (hovering_) pts.push_back(view_->measureOverlay()->pointAt(hover_));
    QPolygonF q = polygonOf(*view_, pts);
    if (isRectangleTool(tool_) && q.size() == 2) {
      const QRectF r = QRectF(q[0], q[1]).normalized();
      q = QPolygonF(r);
    }
    p.setPen(QPen(kPending, 1.5, Qt::DashLine));
    p.setBrush(Qt::NoBrush);
    const bool closed = tool_ == EditTool::kPolygon || tool_ == EditTool::kKeepout ||
                        tool_ == EditTool::kSpeed || isRectangleTool(tool_);
    if (closed && q.size() > 2) {
      p.drawPolygon(q);
    } else {
      p.drawPolyline(q);
    }
    p.setPen(QPen(kPending, 1.5));
    for (const QPointF& c : q) p.drawEllipse(c, 3.0, 3.0);
  }
  p.restore();
}

}  // namespace lidarmap::widgets
