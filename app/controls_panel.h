#pragma once

#include <QString>
#include <QWidget>

#include "costmap/layered_costmap.h"
#include "session/mapping_session.h"
#include "session/scan_filter_stage.h"
#include "session/snapshot.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace lidarmap::app {

// The Controls dock's contents: the software filters before the mapper (range gate min/max in m,
// mean filter over N scans, sliding or device-like), the map resolution (0.02..0.2 m) and the
// robot footprint for the costmap (a circle of robot_radius or a costmap_2d polygon string, plus
// footprint_padding). Filters and footprint apply at once; a new resolution needs a new map, so
// the panel says so and offers "Restart mapping". It only shows and asks: the window forwards
// its signals to the worker. (Inflation has its own controls in the Costmap dock.)
class ControlsPanel : public QWidget {
  Q_OBJECT

 public:
  static constexpr double kMinResolution = 0.02;  // m, HectorOptions' range
  static constexpr double kMaxResolution = 0.2;

  explicit ControlsPanel(QWidget* parent = nullptr);

  // Shows `options` (filters, the resolution in force, the footprint) without emitting.
  void setOptions(const session::SessionOptions& options);
  // The filter counts of the snapshot, and the resolution of its map.
  void showSnapshot(const session::Snapshot& snapshot);

  // What the controls say now.
  session::ScanFilterOptions scanFilter() const;
  double resolution() const;
  // The resolution of the mapping in force (the one of the last restart).
  double activeResolution() const { return active_resolution_; }
  // A restart is needed for the resolution shown to take effect.
  bool restartPending() const;
  QString noteText() const;
  QString statusText() const;
  QString footprintError() const;

 public slots:
  // What the Restart mapping button does.
  void restartMapping();

 signals:
  void scanFilterChanged(const lidarmap::session::ScanFilterOptions& options);
  // Only footprint, robot_radius and footprint_padding are meant.
  void footprintChanged(const lidarmap::costmap::CostmapOptions& footprint);
  // The user asked to restart mapping with this map_resolution (m).
  void restartRequested(double resolution);

 private:
  void filterEdited();
  void footprintEdited();
  void updateNote();

  QCheckBox* gate_box_ = nullptr;
  QDoubleSpinBox* gate_min_ = nullptr;
  QDoubleSpinBox* gate_max_ = nullptr;
  QCheckBox* mean_box_ = nullptr;
  QSpinBox* mean_n_ = nullptr;
  QComboBox* mean_mode_ = nullptr;
  QLabel* filter_error_ = nullptr;
  QLabel* filter_status_ = nullptr;
  QDoubleSpinBox* resolution_spin_ = nullptr;
  QLabel* note_ = nullptr;
  QPushButton* restart_button_ = nullptr;
  QComboBox* footprint_kind_ = nullptr;
  QDoubleSpinBox* radius_spin_ = nullptr;
  QLineEdit* polygon_edit_ = nullptr;
  QDoubleSpinBox* padding_spin_ = nullptr;
  QLabel* footprint_error_ = nullptr;
  double active_resolution_ = 0.05;
};

}  // namespace lidarmap::app
