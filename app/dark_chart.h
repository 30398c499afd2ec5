#pragma once

#include <QColor>
#include <QString>
#include <Qt>

namespace QtCharts {
class QChart;
class QValueAxis;
}  // namespace QtCharts

namespace lidarmap::app {

// The charts of the docks and the Compare window: dark background, light text, small fonts.
inline const QColor kChartText(0xc8, 0xd0, 0xda);
inline const QColor kChartGrid(0x3a, 0x43, 0x50);

// A chart titled `title` with its legend at `legend`.
QtCharts::QChart* darkChart(const QString& title, Qt::Alignment legend = Qt::AlignBottom);
// A value axis with labels in `label_format` (printf style), added to `chart` at `where`.
QtCharts::QValueAxis* darkAxis(QtCharts::QChart* chart, Qt::Alignment where,
                               const QString& label_format);
// 1, 2 or 5 times a power of ten, at least `v` (an axis' upper bound); 1 for v <= 0.
double niceCeil(double v);

}  // namespace lidarmap::app
