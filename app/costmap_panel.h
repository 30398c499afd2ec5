#pragma once

#include <QWidget>
#include <array>

#include "session/cost_image.h"
#include "session/snapshot.h"

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QSlider;

namespace lidarmap::widgets {
class InflationProfileView;
}

namespace lidarmap::app {

// The Costmap dock's contents: a toggle per costmap layer (static, obstacle, inflation, master)
// and for the footprint and the objects, inflation_radius (0..1.5 m) and cost_scaling_factor
// (0.1..50 /m) as a slider and a spin box each, the inflation cost profile that follows them,
// and D_min at 1, 4.3 and 10 m for the scanner's current angular step. It only shows and asks:
// the window forwards its signals (to the map view and to the worker).
class CostmapPanel : public QWidget {
  Q_OBJECT

 public:
  static constexpr double kMaxInflationRadius = 1.5;  // m
  static constexpr double kMinScaling = 0.1;          // 1/m
  static constexpr double kMaxScaling = 50.0;         // 1/m

  explicit CostmapPanel(QWidget* parent = nullptr);

  // Shows these values (clamped to the controls' ranges) without emitting inflationChanged.
  void setInflation(double inflation_radius, double cost_scaling_factor);
  double inflationRadius() const;
  double costScalingFactor() const;
  // Sets a layer's check box without emitting layerToggled.
  void setLayerChecked(session::CostLayer layer, bool on);
  bool layerChecked(session::CostLayer layer) const;
  // The costmap's state, D_min and the inscribed radius of the snapshot.
  void showSnapshot(const session::Snapshot& snapshot);

  widgets::InflationProfileView* profileView() const { return profile_; }
  QString minDetectableText() const;
  QString statusText() const;

 signals:
  // The user changed a control (m, 1/m).
  void inflationChanged(double inflation_radius, double cost_scaling_factor);
  void layerToggled(lidarmap::session::CostLayer layer, bool on);
  void footprintToggled(bool on);
  void objectsToggled(bool on);

 private:
  void radiusFromSlider(int value);
  void scalingFromSlider(int value);
  void valuesEdited();
  void syncSliders();

  std::array<QCheckBox*, session::kCostLayerCount> layer_boxes_{};
  QCheckBox* footprint_box_ = nullptr;
  QCheckBox* objects_box_ = nullptr;
  QDoubleSpinBox* radius_spin_ = nullptr;
  QSlider* radius_slider_ = nullptr;
  QDoubleSpinBox* scaling_spin_ = nullptr;
  QSlider* scaling_slider_ = nullptr;  // logarithmic
  widgets::InflationProfileView* profile_ = nullptr;
  QLabel* status_label_ = nullptr;
  QLabel* dmin_label_ = nullptr;
  double inscribed_radius_ = 0.0;
};

}  // namespace lidarmap::app
