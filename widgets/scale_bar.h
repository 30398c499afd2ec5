#pragma once

#include <QColor>
#include <QFontMetricsF>
#include <QRectF>
#include <QSizeF>
#include <QString>

class QPainter;

namespace lidarmap::widgets {

// What the 2-D views (MapView, ScanView) draw alike over their content.

// A length as "50 cm" below a metre, else "2 m" / "2.5 m".
QString metresText(double m);

// An overlay panel: a rounded box filled with `fill` and a faint light border.
void paintPanel(QPainter& p, const QRectF& r, const QColor& fill);

// A scale bar in a panel in the bottom right corner of `viewport` (px): a bar of a "nice" length
// (1, 2 or 5 times a power of ten metres) at least `min_px` long at `px_per_m`, its length
// above it (measured with `fm`, drawn in the painter's font).
void paintScaleBar(QPainter& p, const QSizeF& viewport, double px_per_m, double min_px,
                   const QFontMetricsF& fm, const QColor& text, const QColor& panel);

}  // namespace lidarmap::widgets
