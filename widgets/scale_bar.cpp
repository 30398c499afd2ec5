#include "scale_bar.h"

#include <QPainter>
#include <QPen>
#include <algorithm>
#include <cmath>

#include "view_transform.h"

namespace lidarmap::widgets {

QString metresText(double m) {
  if (std::abs(m) < 1.0 && m != 0.0) return QStringLiteral("%1 cm").arg(m * 100.0, 0, 'f', 0);
  return QStringLiteral("%1 m").arg(m, 0, 'f', m == std::floor(m) ? 0 : 1);
}

void paintPanel(QPainter& p, const QRectF& r, const QColor& fill) {
  p.setPen(QPen(QColor(255, 255, 255, 24), 1.0));
  p.setBrush(fill);
  p.drawRoundedRect(r, 5, 5);
}

void paintScaleBar(QPainter& p, const QSizeF& viewport, double px_per_m, double min_px,
                   const QFontMetricsF& fm, const QColor& text_colour, const QColor& panel) {
  const double pad = 8.0;
  const double line = fm.height() + 2.0;
  const double bar_m = ViewTransform::niceStep(min_px / px_per_m);
  const double bar_px = bar_m * px_per_m;
  const QString text = metresText(bar_m);
  const double bw = std::max(bar_px, fm.horizontalAdvance(text)) + 2 * pad;
  const QRectF box(viewport.width() - pad - bw, viewport.height() - pad - (line + 14), bw,
                   line + 14);
  paintPanel(p, box, panel);
  const double y = box.bottom() - 8;
  const double x0 = box.right() - pad - bar_px;
  p.setPen(QPen(text_colour, 1.6));
  p.drawLine(QPointF(x0, y), QPointF(x0 + bar_px, y));
  p.drawLine(QPointF(x0, y - 4), QPointF(x0, y + 1));
  p.drawLine(QPointF(x0 + bar_px, y - 4), QPointF(x0 + bar_px, y + 1));
  p.drawText(QRectF(box.left(), box.top() + 2, box.width(), line), Qt::AlignCenter, text);
}

}  // namespace lidarmap::widgets
