#pragma once

#include <QWidget>

namespace lidarmap::widgets {

// A small plot of the inflation layer's cost against the distance from the nearest lethal cell,
// from 0 to inflation_radius + 0.2 m: costmap::inflationCost (254 on the obstacle, 253 within
// the inscribed radius, 252·exp(−cost_scaling_factor·(d − r_inscribed)) beyond it), 0 past
// inflation_radius. Drawn with QPainter; the curve follows every set call.
class InflationProfileView : public QWidget {
  Q_OBJECT

 public:
  explicit InflationProfileView(QWidget* parent = nullptr);

  // m, 1/m, m.
  void setParameters(double inflation_radius, double cost_scaling_factor, double inscribed_radius);
  double inflationRadius() const { return inflation_radius_; }
  double costScalingFactor() const { return cost_scaling_factor_; }
  double inscribedRadius() const { return inscribed_radius_; }
  // The plotted cost at `distance` m (what the curve shows there).
  int costAt(double distance) const;
  // The distance axis' end, m.
  double maxDistance() const { return inflation_radius_ + 0.2; }

  QSize sizeHint() const override { return {300, 150}; }
  QSize minimumSizeHint() const override { return {200, 110}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  double inflation_radius_ = 0.2;
  double cost_scaling_factor_ = 10.0;
  double inscribed_radius_ = 0.2;
};

}  // namespace lidarmap::widgets
