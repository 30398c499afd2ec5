#include "dark_chart.h"

#include <QGraphicsLayout>
#include <QtCharts/QChart>
#include <QtCharts/QLegend>
#include <QtCharts/QValueAxis>
#include <cmath>

namespace lidarmap::app {

using namespace QtCharts;

QChart* darkChart(const QString& title, Qt::Alignment legend) {
  auto* chart = new QChart;
  chart->setTitle(title);
  chart->setBackgroundBrush(QColor(0x1d, 0x22, 0x2a));
  chart->setTitleBrush(kChartText);
  chart->legend()->setLabelColor(kChartText);
  chart->legend()->setAlignment(legend);
  chart->setMargins(QMargins(2, 2, 2, 2));
  chart->layout()->setContentsMargins(0, 0, 0, 0);
  chart->setBackgroundRoundness(0);
  QFont f = chart->titleFont();
  f.setPointSizeF(8.5);
  chart->setTitleFont(f);
  QFont small = chart->legend()->font();
  small.setPointSizeF(7.5);
  chart->legend()->setFont(small);
  return chart;
}

QValueAxis* darkAxis(QChart* chart, Qt::Alignment where, const QString& label_format) {
  auto* a = new QValueAxis(chart);
  a->setLabelFormat(label_format);
  QFont f = a->labelsFont();
  f.setPointSizeF(7.5);
  a->setLabelsFont(f);
  a->setTitleFont(f);
  a->setLabelsColor(kChartText);
  a->setGridLineColor(kChartGrid);
  a->setLinePenColor(kChartGrid);
  chart->addAxis(a, where);
  return a;
}

double niceCeil(double v) {
  if (!(v > 0.0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= v) return m * p;
  }
  return 10.0 * p;
}

}  // namespace lidarmap::app
