#include "inflation_profile_view.h"

#include <QFontMetricsF>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

#include "costmap/inflation_layer.h"

namespace lidarmap::widgets {

namespace {

const QColor kPlotBackground(0x12, 0x15, 0x1a);
const QColor kAxis(0x5a, 0x64, 0x72);
const QColor kGridLine(0x4a, 0x8f, 0xd8, 45);
const QColor kLabel(0x9a, 0xa5, 0xb4);
const QColor kCurve(0xff, 0x5a, 0x5a);
const QColor kInscribed(0x00, 0xe5, 0xff);
const QColor kRadius(0xe0, 0xa8, 0x3c);

}  // namespace

InflationProfileView::InflationProfileView(QWidget* parent) : QWidget(parent) {
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Preferred);
}

void InflationProfileView::setParameters(double inflation_radius, double cost_scaling_factor,
                                         double inscribed_radius) {
  if (inflation_radius == inflation_radius_ && cost_scaling_factor == cost_scaling_factor_ &&
      inscribed_radius == inscribed_radius_)
    return;
  inflation_radius_ = std::max(0.0, inflation_radius);
  cost_scaling_factor_ = cost_scaling_factor;
  inscribed_radius_ = std::max(0.0, inscribed_radius);
  update();
}

int InflationProfileView::costAt(double distance) const {
  if (distance > inflation_radius_) return 0;
  return costmap::inflationCost(distance, inscribed_radius_, cost_scaling_factor_);
}

void InflationProfileView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing, true);
  p.fillRect(rect(), kPlotBackground);
  QFont f = font();
  f.setPixelSize(10);
  p.setFont(f);
  const QFontMetricsF fm(f);
  const QRectF plot = QRectF(rect()).adjusted(fm.horizontalAdvance(QStringLiteral("254")) + 10, 8,
                                              -10, -(fm.height() + 8));
  if (plot.width() < 20 || plot.height() < 20) return;
  const double d_max = maxDistance();
  const auto px = [&](double d) { return plot.left() + d / d_max * plot.width(); };
  const auto py = [&](double cost) { return plot.bottom() - cost / 255.0 * plot.height(); };

  // Grid and labels: costs 0, 128, 253; distances every 0.1 m (0.2 m / 0.5 m when crowded).
  p.setPen(QPen(kGridLine, 1.0));
  for (int c : {0, 128, 253}) {
    p.drawLine(QPointF(plot.left(), py(c)), QPointF(plot.right(), py(c)));
  }
  const double step = d_max > 1.2 ? 0.5 : (d_max > 0.6 ? 0.2 : 0.1);
  for (double d = 0.0; d <= d_max + 1e-9; d += step) {
    p.setPen(QPen(kGridLine, 1.0));
    p.drawLine(QPointF(px(d), plot.top()), QPointF(px(d), plot.bottom()));
    p.setPen(kLabel);
    const QString t = QString::number(d, 'f', 1) + (d + step > d_max + 1e-9 ? tr(" m") : QString());
    // Centred under the tick, but kept inside the widget (the last label carries the unit).
    const double tw = fm.horizontalAdvance(t);
    const double x = std::min(px(d) - tw / 2, width() - tw - 2.0);
    p.drawText(QPointF(x, plot.bottom() + fm.ascent() + 3), t);
  }
  p.setPen(kLabel);
  for (int c : {0, 128, 253}) {
    const QString t = QString::number(c);
    p.drawText(QPointF(plot.left() - fm.horizontalAdvance(t) - 4, py(c) + fm.ascent() / 2 - 1), t);
  }

  // The inscribed radius and the inflation radius.
  const auto marker = [&](double d, const QColor& c, const QString& text) {
    if (d > d_max) return;
    p.setPen(QPen(c, 1.0, Qt::DashLine));
    p.drawLine(QPointF(px(d), plot.top()), QPointF(px(d), plot.bottom()));
    p.setPen(c);
    p.drawText(QPointF(px(d) + 3, plot.top() + fm.ascent()), text);
  };
  marker(inscribed_radius_, kInscribed, tr("inscribed"));
  marker(
      inflation_radius_, kRadius,
      inflation_radius_ > inscribed_radius_ + 0.08 * d_max || inflation_radius_ < inscribed_radius_
          ? tr("radius")
          : QString());

  // The curve, one sample per pixel column (steps stay steps: the cost is piecewise).
  QPainterPath curve;
  const int n = std::max(2, static_cast<int>(plot.width()));
  for (int i = 0; i <= n; ++i) {
    const double d = d_max * i / n;
    const QPointF q(px(d), py(costAt(d)));
    if (i == 0)
      curve.moveTo(q);
    else
      curve.lineTo(q);
  }
  p.setPen(QPen(kCurve, 2.0, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
  p.setBrush(Qt::NoBrush);
  p.drawPath(curve);
  p.setPen(QPen(kAxis, 1.0));
  p.drawLine(plot.bottomLeft(), plot.bottomRight());
  p.drawLine(plot.bottomLeft(), plot.topLeft());
}

}  // namespace lidarmap::widgets
